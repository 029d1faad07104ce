//! Arrangements of polygons: the planar subdivision and each face's containing set.
