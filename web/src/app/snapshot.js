// What the page reports of itself: one plain object with the parts' state, read by the tests
// (window.panowalk.state()) and by the HUD when it redraws. Built on demand, never kept.

import { isFullscreen } from "../ui/fullscreen.js";

/** The snapshot from main.js's parts; those not built yet (early in boot, or boot failed) are undefined. */
export function snapshot(parts) {
  const { status, view, camera, angles, frame, loading, wakeLock, errorCard, transitionChoice } = parts;
  const { pipeline, session, scenes, walk, viewer, recordButton, sensorCheck, calibration } = parts;
  const { walkStatus, edgeLinks, menu } = parts;
  const replayer = session?.replayer;
  const recorder = recordButton?.recorder ?? null;
  return {
    ready: status.ready,
    scene: scenes?.current?.id ?? null,
    sceneTitle: scenes?.current?.title ?? null,
    tourTitle: walk?.tour?.title ?? null,
    cameraQuaternion: [camera.w, camera.x, camera.y, camera.z],
    coreQuaternion: pipeline ? pipeline.quaternion() : null,
    yaw: angles.yaw,
    viewBearing: scenes?.current ? frame.bearingAt(angles.yaw) : null,
    pitch: angles.pitch,
    roll: angles.roll,
    fov: view.fov,
    steps: pipeline ? pipeline.stepCount() : 0,
    cadence: pipeline ? pipeline.cadence() : NaN,
    bias: pipeline ? pipeline.bias() : [0, 0, 0],
    rest: pipeline ? pipeline.rest() : false,
    initialized: pipeline ? pipeline.initialized() : false,
    source: session?.source ?? "drag",
    sensorStatus: session?.motion.status ?? "off",
    gyro: session?.gyro ?? true,
    screenAngle: pipeline ? pipeline.angle() : 0,
    screenGuess: session?.screenGuess ? { ...session.screenGuess } : null,
    sampleRate: pipeline ? pipeline.sampleRate() : 0,
    samples: pipeline?.samples ?? 0,
    fading: viewer ? viewer.fading() : false,
    transition: { choice: transitionChoice, running: viewer?.transition() ?? null, last: walk?.lastTransition ?? null },
    replay: replayer ? { done: replayer.done, progress: replayer.progress() } : null,
    recording: recorder !== null,
    recordingProgress: recorder?.progress() ?? null,
    leftRecordings: status.leftRecordings,
    sensorCheck: sensorCheck ? {
      active: sensorCheck.active,
      progress: sensorCheck.check?.progress() ?? 0,
      text: sensorCheck.text.textContent,
      curve: sensorCheck.plot.childElementCount > 0,
    } : null,
    calibration: calibration ? {
      active: calibration.active,
      progress: pipeline.core.calibrationProgress(),
      text: calibration.text.textContent,
    } : null,
    lastStep: walk?.lastStep ?? null,
    walking: walkStatus ? { ...walkStatus.snapshot(), feedback: walk?.feedback ?? null } : null,
    stepsNeeded: walk ? walk.stepsNeeded() : null,
    loading: { ...loading.info, detail: scenes?.loadingState() ?? null },
    image: scenes ? { quality: scenes.quality, shown: scenes.shown.slice() } : null,
    edgeLinks: edgeLinks ? edgeLinks.snapshot() : [],
    wakeLock: wakeLock.state,
    fullscreen: isFullscreen(),
    menuOpen: menu?.isOpen ?? false,
    startPanel: !document.getElementById("start").hidden,
    errorCard: errorCard.visible ? errorCard.message : null,
    offline: navigator.onLine === false,
    note: status.note,
    error: status.error,
    maxTextureSize: viewer?.maxTextureSize ?? 0,
    frames: status.frames,
  };
}
