// Loads the WASM core in Node: the same --target web build the browser uses, with an explicit init.

import { readFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { initSync, MotionCore } from "../wasm-core/pkg/panowalk_core.js";

const wasmPath = join(dirname(fileURLToPath(import.meta.url)), "../wasm-core/pkg/panowalk_core_bg.wasm");
/** The module's linear memory (its size shows whether the core leaks). */
export const wasmMemory = initSync({ module: readFileSync(wasmPath) }).memory;

export const METHODS = ["gyro", "static", "seed", "fused"];
export const FLAG_REST = 1;
export const FLAG_ACCEL_TRUSTED = 2;
export const FLAG_INITIALIZED = 4;
export const FLAG_LARGE_BIAS = 8;
/** Column of the flags (FLAG_* bits) in each estimate. */
export const FLAGS_COLUMN = 7;
/** Column of the running step count in each estimate. */
export const STEPS_COLUMN = 8;
export { MotionCore };
