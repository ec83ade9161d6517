// Messages to the person: one line each, text only (textContent), optional action button.

export class Messages {
  constructor(container) {
    this.container = container;
    this.items = new Map(); // key → element
    this.lastError = null;
  }

  /** Shows (or replaces) message `key`. level: "info" | "warn" | "error". action: {label, run}
   * or a list of them. */
  show(key, text, level = "info", action = null) {
    this.hide(key);
    const el = document.createElement("div");
    el.className = `msg msg-${level}`;
    el.setAttribute("role", level === "error" ? "alert" : "status");
    el.dataset.key = key;
    const span = document.createElement("span");
    span.textContent = text;
    el.append(span);
    for (const a of action ? [action].flat() : []) {
      const b = document.createElement("button");
      b.type = "button";
      b.textContent = a.label;
      b.addEventListener("click", () => a.run());
      el.append(b);
    }
    const close = document.createElement("button");
    close.type = "button";
    close.className = "msg-close";
    close.setAttribute("aria-label", "Dismiss");
    close.textContent = "×";
    close.addEventListener("click", () => this.hide(key));
    el.append(close);
    this.container.append(el);
    this.items.set(key, el);
    if (level === "error") this.lastError = text;
  }

  hide(key) {
    this.items.get(key)?.remove();
    this.items.delete(key);
  }
}
