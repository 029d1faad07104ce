//! Proximity probing: reconstruct an unknown convex polygon, identify a known one
//! (Adler, Panahi, van der Stappen & Goldberg, Algorithms 1 and 2).
