// Batches through the WASM core with one copy in and none out: the rows go straight into the
// module's memory and the estimates are read where the core wrote them. Browser and Node alike.

/** Most rows per call (the core's MAX_INPUT_ROWS). */
export const MAX_ROWS = 1 << 16;

/**
 * Runs `rows` (a Float64Array of whole rows, MotionCore.inputStride() = 7 numbers each; at most
 * MAX_ROWS rows) through `core`; returns a view of their estimates (MotionCore.outputStride() = 9
 * numbers each) in `memory` (the module's WebAssembly.Memory). The view is valid until the next
 * call into the module (any call may grow the memory and detach it): copy what must be kept.
 */
export function pushRows(core, memory, rows, inputStride = 7, outputStride = 9) {
  if (rows.length % inputStride !== 0) throw new RangeError(`pushRows: ${rows.length} numbers is not a whole number of ${inputStride}-number rows`);
  const n = rows.length / inputStride;
  if (n > MAX_ROWS) throw new RangeError(`pushRows: ${n} rows in one call (at most ${MAX_ROWS})`);
  const input = core.inputBuffer(n);
  if (input === 0 && n > 0) throw new RangeError(`pushRows: the core made no room for ${n} rows`);
  new Float64Array(memory.buffer, input, rows.length).set(rows);
  const out = core.pushInput(); // the memory may have grown: make the view only now
  return new Float64Array(memory.buffer, out, n * outputStride);
}
