//! Analytic stable poses of parts pushed against fences: the corner potential
//! (Jia & Erdmann 1994, §3.1, Fig. 7) and the single-fence radius and push functions
//! (Goldberg 1993).
