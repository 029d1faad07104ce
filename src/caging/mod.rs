//! Coverage diameters and caging with disc robots (Vongmasa & Sudsang).
