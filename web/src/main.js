// PanoWalk: sensors or a replayed log → pipeline (core + steps) → camera and tour → viewer, HUD.
// Boot below wires the parts together; the frame loop at the bottom is the only place the camera is set.

import "./style.css";
import init from "../../wasm-core/pkg/panowalk_core.js";
import wasmUrl from "../../wasm-core/pkg/panowalk_core_bg.wasm?url";
import { DEFAULT_METHOD, MotionPipeline } from "./pipeline.js";
import { TourFrame } from "./tour-frame.js";
import { Session } from "./app/session.js";
import { snapshot } from "./app/snapshot.js";
import { buildMenu } from "./app/menu-items.js";
import { Walk } from "./app/walk.js";
import { ScreenWakeLock } from "./app/wake-lock.js";
import { Viewer } from "./viewer/viewer.js";
import { DragControls } from "./viewer/controls.js";
import { readScreenAngle, watchScreenAngle } from "./sensors/screen.js";
import { secureContextProblem } from "./sensors/permissions.js";
import { sceneById } from "./scenes/tour-source.js";
import { pictureBand, SceneManager } from "./scenes/scenes.js";
import { RecordingStore } from "./replay/store.js";
import { Messages } from "./ui/messages.js";
import { Hud } from "./ui/hud.js";
import { CalibrationPanel } from "./ui/calibration.js";
import { SensorCheckPanel } from "./ui/sensor-check.js";
import { LinksBar } from "./ui/links.js";
import { EdgeLinks } from "./ui/edge-links.js";
import { MiniMap } from "./ui/minimap.js";
import { WalkStatus } from "./ui/walk-status.js";
import { LoadingIndicator } from "./ui/loading.js";
import { ErrorCard } from "./ui/error-card.js";
import { RecordButton, offerLeftRecordings } from "./ui/recording.js";
import { registerServiceWorker } from "./pwa/register.js";
import { DEG } from "./util/angles.js";

const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);
const messages = new Messages($("messages"));
const loading = new LoadingIndicator($("loading"));
const DEMO_TOUR = `${import.meta.env.BASE_URL}panoramas/tour.json`;
const tourUrl = params.get("tour") ?? DEMO_TOUR;

// The drag offset on top of the gyro (radians) and the zoom (degrees); the controls change it.
const view = { dragYaw: 0, dragPitch: 0, fov: 75 };
const camera = { x: 0, y: 0, z: 0, w: 1 }; // the camera's quaternion, set once per frame
const angles = { yaw: 0, pitch: 0, roll: 0 }; // the camera's yaw, pitch and roll, degrees
const frame = new TourFrame(); // which camera yaw shows which tour bearing
const status = { ready: false, error: null, fatal: null, note: null, frames: 0, leftRecordings: null };
const wakeLock = new ScreenWakeLock();
const errorCard = new ErrorCard($("error-card"), {
  retry: () => retry(),
  openDemo: tourUrl === DEMO_TOUR ? null : () => location.assign(location.pathname),
});
let retry = () => location.reload(); // until the tour can be opened again by itself
let viewer, pipeline, scenes, session, walk, hud, calibration, sensorCheck, recordButton;
let links, edgeLinks, minimap, walkStatus, menu;
let transitionChoice = localStorage.getItem("panowalk.transition") ?? "tour";
let sceneBand = null; // a cropped panorama's pitch band (radians): the drag stays inside it

/** The Start panel (or the error card instead of it) is up: the ways on and Recenter wait. */
function setStartVisible(on) {
  $("start").hidden = !on || errorCard.visible;
  document.body.classList.toggle("starting", !$("start").hidden || errorCard.visible);
}

/** A problem: a message, or with `fatal` the error card in place of the Start panel. */
function fail(message, { fatal = false } = {}) {
  status.error = message;
  if (!fatal) {
    messages.show("error", message, "error");
    return;
  }
  status.fatal = message;
  loading.set(null);
  errorCard.show(message);
  setStartVisible(false);
}

/** The menu's "Moving on" choice, kept for the next visit. */
function chooseTransition(choice) {
  transitionChoice = choice;
  localStorage.setItem("panowalk.transition", choice);
}

/** What the page reports of itself (app/snapshot.js), for tests and the HUD's text. */
function state() {
  return snapshot({
    status, view, camera, angles, frame, loading, wakeLock, errorCard, transitionChoice,
    pipeline, session, scenes, walk, viewer, recordButton, sensorCheck, calibration, walkStatus, edgeLinks, menu,
  });
}
// state() for tests and the curious; recordingText() is the log being recorded, as it would download.
window.panowalk = { state, recordingText: () => recordButton?.recorder?.text() ?? null };

// ---- boot -------------------------------------------------------------------------------------

async function main() {
  const store = RecordingStore.open(); // first: left recordings are offered even if the core cannot start
  offerLeftRecordings(store, messages)
    .catch(() => {})
    .then(() => (status.leftRecordings = "offered"));
  watchOnline();
  try {
    await init({ module_or_path: wasmUrl });
  } catch (e) {
    fail(`The motion core (WebAssembly) could not start: ${e.message}`, { fatal: true });
    return;
  }
  try {
    viewer = new Viewer($("view"));
  } catch (e) {
    fail(`This browser cannot draw the panorama (WebGL unavailable: ${e.message}).`, { fatal: true });
    return;
  }
  // ?maxTexture=N pretends the GPU takes at most N px (tests the downscaling path on any machine).
  const cap = Number(params.get("maxTexture"));
  if (cap >= 256) viewer.maxTextureSize = Math.min(viewer.maxTextureSize, cap);
  try {
    pipeline = new MotionPipeline(params.get("method") ?? DEFAULT_METHOD); // ?method= compares the core's estimators
  } catch (e) {
    fail(`Unknown ?method: ${e.message}`);
    pipeline = new MotionPipeline();
  }
  pipeline.screenAngle = readScreenAngle();
  watchScreenAngle((a) => pipeline.screen(performance.now() / 1000, a));

  session = new Session({
    pipeline,
    frame,
    view,
    camera,
    angles,
    messages,
    fail,
    speed: Number(params.get("speed")) || 1,
    onSource: (source) => {
      $("source").textContent = SOURCE_WORDS[source];
      if (source === "replay") setStartVisible(false);
    },
  });
  const titleOf = (id) => sceneById(walk.tour, id)?.title ?? id;
  const go = (id) => walk.goTo(id);
  links = new LinksBar($("links"), { titleOf, go });
  edgeLinks = new EdgeLinks($("edge-links"), { titleOf, go });
  minimap = new MiniMap($("minimap"));
  walkStatus = new WalkStatus($("walk-status"), { live: () => session.source === "live" });
  scenes = new SceneManager(viewer, frame, {
    onError: fail,
    onNote: (n) => {
      status.note = n;
      if (n) messages.show("note", n, "info");
      else messages.hide("note");
    },
    onScene: (scene) => {
      $("scene-title").textContent = scene.title;
      $("scene-title").title = scene.title;
      $("credit").textContent = scene.credit ?? "";
      links.show(scene);
      sceneBand = pictureBand(scene)?.map((d) => d * DEG) ?? null;
      edgeLinks.setScene(scene, performance.now());
      minimap.setScene(walk.tour, scene);
    },
  });
  const onTour = (tour) => ($("tour-title").textContent = tour.title || "");
  const reducedMotion = matchMedia("(prefers-reduced-motion: reduce)");
  const transition = () => (transitionChoice === "tour" && reducedMotion.matches ? "fade" : transitionChoice);
  const onFeedback = (f) => walkStatus.push(f);
  walk = new Walk({ scenes, frame, session, messages, fail, onTour, transition, onFeedback });
  pipeline.on("step", (step) => walk.onStep(step));

  const controls = new DragControls(viewer.canvas, view, {
    onTap: (x, y) => {
      const hit = viewer.pick(x, y);
      if (hit?.to) walk.goTo(hit.to);
    },
  });
  controls.connect();
  const startSensors = () => {
    setStartVisible(false);
    return session.startSensors();
  };
  hud = new Hud($("hud"));
  calibration = new CalibrationPanel($("calibration"), {
    start: (s) => pipeline.core.calibrate(s),
    progress: () => pipeline.core.calibrationProgress(),
    bias: () => pipeline.bias(),
    available: () => session.source !== "drag",
    startSensors,
  });
  sensorCheck = new SensorCheckPanel($("check"), pipeline, { available: () => pipeline.samples > 0 });
  recordButton = new RecordButton($("record"), { pipeline, messages, store, indicator: $("rec-indicator") });
  menu = buildMenu({
    session, pipeline, hud, calibration, sensorCheck, recordButton, startSensors, transitionChoice, chooseTransition,
    walk, frame, angles, scenes, links, messages, // for Make a tour and Author mode
  });

  $("start-button").addEventListener("click", startSensors);
  $("drag-only").addEventListener("click", () => setStartVisible(false));
  $("recenter").addEventListener("click", () => session.recenter(scenes.current?.startBearing ?? 0));
  $("source").textContent = SOURCE_WORDS.drag;
  const insecure = secureContextProblem();
  if (insecure) $("start-note").textContent = insecure;
  if (params.has("hud")) hud.toggle(true);

  requestAnimationFrame(animate);
  retry = async () => {
    status.fatal = null;
    status.error = null;
    setStartVisible(true);
    await openTour();
  };
  await openTour();
  status.ready = true;
  if (params.has("replay")) session.replay(params.get("replay"));
  registerServiceWorker({
    show: (key, ...rest) => (key === "offline" && status.fatal ? null : messages.show(key, ...rest)),
    hide: (key) => messages.hide(key),
  });
}

const SOURCE_WORDS = {
  live: "The view follows your phone's motion.",
  replay: "The view follows a recording.",
  drag: "Drag (or use the arrow keys) to look around.",
};

async function openTour() {
  const ok = await walk.open(tourUrl);
  if (ok) setStartVisible(!$("start").hidden && session.source !== "replay");
  return ok;
}

/** "offline" in the header while the network is gone. */
function watchOnline() {
  const set = () => ($("offline").hidden = navigator.onLine !== false);
  addEventListener("online", set);
  addEventListener("offline", set);
  set();
}

/** The loading bar from what is loading now. */
function showLoading() {
  if (status.fatal) return loading.set(null);
  if (walk.opening) return loading.set("tour");
  const l = scenes.loadingState();
  const offline = navigator.onLine === false;
  if (!l) return loading.set(null);
  if (l.variant === "large") return loading.set("large", l.progress, { quiet: true, offline });
  const phase = l.blank ? "image" : scenes.quality === "preview" && !scenes.pending ? "full" : "image";
  loading.set(phase, l.progress, { offline });
}

/**
 * Drag alone over a cropped panorama: the view's centre stays in the picture's band (with the
 * phone's motion the pitch is the phone's own, and is left alone).
 */
function keepInPicture() {
  view.pitchRange = sceneBand && !session.usesGyro() ? sceneBand : null;
  if (view.pitchRange) view.dragPitch = Math.max(view.pitchRange[0], Math.min(view.pitchRange[1], view.dragPitch));
}

// ---- frame loop -------------------------------------------------------------------------------

function animate(now) {
  requestAnimationFrame(animate);
  session.update(now); // replayed events due by now, the sensors' status
  pipeline.flush(); // the batch to the core: the newest attitude, and its steps to walk.onStep
  session.aim(); // camera and angles from the newest attitude (re-anchoring a new source)
  viewer.render(camera, view.fov, now);
  if (scenes.current) {
    const bearing = frame.bearingAt(angles.yaw);
    const half = viewer.halfWidthDeg();
    links.update(bearing);
    edgeLinks.update(bearing, half, now);
    minimap.update(bearing, half, walk.feedback?.kind === "toward" ? walk.feedback.to : null);
  }
  walkStatus.update(now);
  recordButton.update(now);
  showLoading();
  wakeLock.want(session.usesGyro());
  keepInPicture();
  calibration.update();
  sensorCheck.update(pipeline.rest());
  hud.update(now, state); // builds the snapshot only when it redraws
  status.frames++;
}

main().catch((e) => fail(`Unexpected error: ${e.message}`, { fatal: true }));
