#pragma once
//! \file Process-wide settings of the vision library's OpenCV runtime.

namespace pickline::vision {

//! Threads OpenCV may use inside one call (1 = the calling thread only, for one-core figures;
//! 0 = OpenCV's default).
void set_thread_count(int threads);

}  // namespace pickline::vision
