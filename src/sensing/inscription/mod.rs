//! Sensing by inscription: poses of a known convex part consistent with cone views
//! (Jia & Erdmann 1994, §2 and §4).
