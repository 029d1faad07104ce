//! Largest inscribed circles of polygonal regions.
