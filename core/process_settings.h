#pragma once

namespace yardstick {

// Process-wide settings every yardstick program (the CLI, the benches) makes first, before any
// thread starts:
// - OpenCV's own log lines are silenced: our messages name the file and field, and OpenCV's
//   backend probing (for a video it cannot open, say) would only bury them.
// - glibc's allocator keeps freed memory for reuse instead of returning it to the kernel. A
//   frame's images are 6-30 MB each; with glibc's defaults most of them are mapped afresh per
//   frame and every 4 KB page then costs a page fault on first touch. Measured on the 2-core
//   machine (render_bench, paper_yard): render + sensor 166 -> 56 ms/frame, render + sensor +
//   PNG 236 -> 124 ms/frame (docs/design/renderer-backend.md). Values are unaffected.
void ApplyProcessSettings();

}  // namespace yardstick
