//! Step detection from accelerationIncludingGravity (issue 4): not written yet.
