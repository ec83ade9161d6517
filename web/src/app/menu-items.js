// The menu's items: when each applies (the menu only offers what works now) and what each does,
// including Make a tour and Author mode (issue 17), each loaded on first use, in the "tours" slot.

import { secureContextProblem } from "../sensors/permissions.js";
import { Menu } from "../ui/menu.js";
import { fullscreenSupported, isFullscreen, toggleFullscreen } from "../ui/fullscreen.js";
import { acceptLogFiles } from "../ui/drop.js";

const $ = (id) => document.getElementById(id);

/**
 * The menu over index.html's #menu, wired to main.js's parts. startSensors(): the Start tap's
 * action; transitionChoice: the choice on open, chooseTransition(choice) stores a new one.
 */
export function buildMenu(parts) {
  const { session, pipeline, hud, calibration, sensorCheck, recordButton, startSensors } = parts;
  const menu = new Menu($("menu-button"), $("menu"), $("menu-scrim"), items(session, pipeline, hud, recordButton));
  $("gyro").addEventListener("click", () => session.toggleGyro());
  $("use-sensors").addEventListener("click", startSensors);
  $("hud-toggle").addEventListener("click", () => hud.toggle());
  $("calibrate").addEventListener("click", () => calibration.open());
  $("sensor-check").addEventListener("click", () => sensorCheck.open());
  $("fullscreen").addEventListener("click", () => toggleFullscreen());
  $("transition").value = parts.transitionChoice;
  $("transition").addEventListener("change", (e) => parts.chooseTransition(e.target.value));
  $("replay-screen").addEventListener("change", (e) => session.chooseScreenAngle(Number(e.target.value)));
  acceptLogFiles($("replay-file"), (file) => session.replay(file)); // or a log dropped on the page
  // Record: its RecordButton (ui/recording.js) listens to it itself.
  addTourTools(menu, parts);
  return menu;
}

/** The items index.html puts in the menu: when each applies, its state and its label. */
function items(session, pipeline, hud, recordButton) {
  const sensorsPossible = () => !secureContextProblem() && "DeviceMotionEvent" in window;
  const moving = () => session.source !== "drag";
  return [
    {
      el: $("use-sensors"),
      visible: () => session.source === "drag" && session.motion.status === "off" && sensorsPossible(),
    },
    {
      el: $("gyro"),
      visible: moving,
      pressed: () => session.gyro,
      label: () => `Follow the ${session.source === "replay" ? "recording" : "phone"}: ${session.gyro ? "on" : "off"}`,
    },
    { el: $("calibrate"), visible: moving },
    { el: $("sensor-check"), visible: () => moving() && pipeline.samples > 0 },
    {
      el: $("replay-screen-item"),
      visible: () => session.screenGuess?.angle != null,
      sync: () => ($("replay-screen").value = String(session.screenGuess.angle)),
    },
    { el: $("hud-toggle"), pressed: () => hud.visible },
    { el: $("record"), visible: () => session.source === "live" || recordButton.recorder !== null },
    {
      el: $("fullscreen"),
      visible: fullscreenSupported,
      label: () => (isFullscreen() ? "Leave fullscreen" : "Fullscreen"),
    },
  ];
}

/** Make a tour and Author mode: their code is imported on the first tap. */
function addTourTools(menu, { walk, frame, angles, scenes, links, messages }) {
  const openStoredTour = (url) => {
    const address = new URL(location.href);
    address.searchParams.set("tour", url); // a reload reopens it
    history.replaceState(null, "", address);
    return walk.open(url);
  };
  const unloaded = (e) => messages.show("lazy", `This part of the app could not be loaded (${e.message}).`, "error");
  const tool = { container: document.body, messages };
  menu.add({
    id: "make-tour",
    label: "Make a tour from your photos",
    run: () =>
      import("../tourmaker/panel.js").then(
        (m) => m.openTourMaker({ ...tool, onOpenTour: openStoredTour }),
        unloaded,
      ),
  });
  menu.add({
    id: "author",
    label: "Author mode: north and links",
    run: () =>
      import("../author/panel.js").then(
        (m) => m.openAuthorMode({ ...tool, frame, angles, scenes, onEdited: (s) => links.show(s) }),
        unloaded,
      ),
  });
}
