#pragma once

/// How a process that synthesizes should set up glibc's heap, once, at the start of main.

namespace humsynth::app {

/// A synthesis allocates and frees per-frame arrays joint after joint. glibc serves each array
/// over 128 KiB by a fresh mmap and unmaps it on free, so every joint page-faults its memory in
/// again: 10 % of a 1,500-frame `synth`, and twice the time of the closed form in a benchmark.
/// This keeps freed memory in the heap for reuse. No effect without glibc.
void KeepFreedArraysInTheHeap();

}  // namespace humsynth::app
