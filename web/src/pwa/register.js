// Service worker registration (vite-plugin-pwa, registerType "prompt"): a new deployed version
// waits until the person taps Reload; "ready to work offline" is said once.

import { registerSW } from "virtual:pwa-register";

export function registerServiceWorker(messages) {
  if (!("serviceWorker" in navigator)) return;
  const update = registerSW({
    onNeedRefresh() {
      messages.show("update", "A new version of PanoWalk is available.", "info", {
        label: "Reload",
        run: () => update(true),
      });
    },
    onOfflineReady() {
      messages.show("offline", "Ready to work offline.", "info");
      setTimeout(() => messages.hide("offline"), 4000);
    },
    onRegisterError(e) {
      // Plain words on the screen (private windows and some browsers refuse service workers);
      // the reason for whoever debugs it.
      console.warn("service worker not registered:", e);
      messages.show("sw", "Offline mode is not available in this browser; the tour still works online.", "warn");
    },
  });
}
