//! Sensing by point sampling: region basis, greedy hitting set and robust sample points that tell
//! a finite set of poses apart (Jia & Erdmann 1994, §3).
