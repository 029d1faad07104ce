//! Parsing of user-typed quantities: angles with an optional `deg` suffix, points and poses.

use crate::geometry::{Point, Pose};

/// Parses an angle: a number of radians, or a number followed by `deg` (`"45deg"`, `"-90 deg"`).
///
/// ```
/// assert_eq!(tabletop::units::parse_angle("180deg").unwrap(), std::f64::consts::PI);
/// assert_eq!(tabletop::units::parse_angle("0.5").unwrap(), 0.5);
/// assert!(tabletop::units::parse_angle("nan").is_err());
/// ```
pub fn parse_angle(s: &str) -> Result<f64, String> {
    let t = s.trim();
    let (num, deg) = match t.strip_suffix("deg") {
        Some(n) => (n.trim(), true),
        None => (t, false),
    };
    let v: f64 = num
        .parse()
        .map_err(|_| format!("`{s}` is not an angle (radians, or degrees with a `deg` suffix)"))?;
    if !v.is_finite() {
        return Err(format!("angle `{s}` is not finite"));
    }
    Ok(if deg { v.to_radians() } else { v })
}

/// Parses a finite number.
pub fn parse_number(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a number"))?;
    if !v.is_finite() {
        return Err(format!("`{s}` is not finite"));
    }
    Ok(v)
}

/// Parses `X,Y`.
pub fn parse_point(s: &str) -> Result<Point, String> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != 2 {
        return Err(format!("`{s}` is not a point: expected X,Y"));
    }
    Ok(Point::new(parse_number(parts[0])?, parse_number(parts[1])?))
}

/// Parses `X,Y,THETA` (THETA in radians or with a `deg` suffix).
pub fn parse_pose(s: &str) -> Result<Pose, String> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != 3 {
        return Err(format!("`{s}` is not a pose: expected X,Y,THETA"));
    }
    Ok(Pose::new(
        parse_number(parts[0])?,
        parse_number(parts[1])?,
        parse_angle(parts[2])?,
    ))
}

/// Parses a vertex list `"x,y x,y x,y ..."` (whitespace-separated points).
pub fn parse_vertices(s: &str) -> Result<Vec<Point>, String> {
    let pts: Result<Vec<Point>, String> = s.split_whitespace().map(parse_point).collect();
    let pts = pts?;
    if pts.is_empty() {
        return Err("empty vertex list: expected \"x,y x,y x,y ...\"".into());
    }
    Ok(pts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_rejects() {
        assert!((parse_angle("90deg").unwrap() - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!((parse_angle(" -45 deg ").unwrap() + std::f64::consts::FRAC_PI_4).abs() < 1e-15);
        assert!(parse_angle("inf").is_err());
        assert!(parse_angle("deg").is_err());
        assert_eq!(parse_point("1,2").unwrap(), Point::new(1.0, 2.0));
        assert!(parse_point("1,2,3").is_err());
        assert!(parse_pose("1,2,30deg").is_ok());
        assert!(parse_pose("1,2").is_err());
        assert_eq!(parse_vertices("0,0 1,0 0,1").unwrap().len(), 3);
        assert!(parse_vertices("0,0 1,x").is_err());
    }
}
