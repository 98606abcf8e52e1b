// Process-wide allocator settings for planning. The equilibrium LPs (CLP) allocate and free
// arrays of a few MB per solve; glibc's defaults hand the freed heap top back to the kernel
// after each solve and mmap large arrays afresh, so every LP pays page faults again. Keeping
// freed memory in the process cut a 200-carton order at equilibrium from 619 to 202 ms of CPU
// (lateral_g 0) and from 10.7 to 7.3 s (lateral_g 0.2), with identical plans
// (docs/benchmarks.md, "Lateral margin and cost"). The price: up to kTrimThreshold of freed
// heap stays resident per arena instead of being returned at once.
#pragma once

namespace jp::service {

// Call once, first thing in main, before any thread starts. False if glibc refused a setting
// (the process then runs with its defaults, which are correct, only slower).
bool KeepFreedMemoryForPlanning();

}  // namespace jp::service
