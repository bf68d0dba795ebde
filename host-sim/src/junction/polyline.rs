//! A path or lane in the plane as a polyline, measured by arc length (metres; SUMO's `shape`
//! attribute, or a junction file's `path`).

use std::fmt;

/// A point in the plane, metres.
pub type Point = [f64; 2];

/// Why a list of points is not a polyline.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PolylineError {
    /// Fewer than two points.
    TooShort,
    /// A coordinate that is not finite.
    NotFinite,
    /// All points coincide: the polyline has no length.
    NoLength,
}

impl fmt::Display for PolylineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PolylineError::TooShort => write!(f, "a path needs at least two points"),
            PolylineError::NotFinite => write!(f, "a coordinate is not a finite number"),
            PolylineError::NoLength => write!(f, "the points coincide: the path has no length"),
        }
    }
}

impl std::error::Error for PolylineError {}

/// A polyline with its cumulative arc length at every vertex.
#[derive(Clone, Debug, PartialEq)]
pub struct Polyline {
    points: Vec<Point>,
    at: Vec<f64>,
}

fn dist(a: Point, b: Point) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

impl Polyline {
    /// A polyline through `points`; repeated points are dropped.
    pub fn new(points: &[Point]) -> Result<Polyline, PolylineError> {
        if points.iter().flatten().any(|c| !c.is_finite()) {
            return Err(PolylineError::NotFinite);
        }
        if points.len() < 2 {
            return Err(PolylineError::TooShort);
        }
        let mut kept: Vec<Point> = Vec::with_capacity(points.len());
        let mut at = Vec::with_capacity(points.len());
        for &p in points {
            match kept.last() {
                Some(&q) if dist(p, q) == 0.0 => {}
                Some(&q) => {
                    at.push(at.last().copied().unwrap_or(0.0) + dist(p, q));
                    kept.push(p);
                }
                None => {
                    at.push(0.0);
                    kept.push(p);
                }
            }
        }
        if kept.len() < 2 {
            return Err(PolylineError::NoLength);
        }
        Ok(Polyline { points: kept, at })
    }

    /// The vertices.
    pub fn points(&self) -> &[Point] {
        &self.points
    }

    /// Total arc length, metres.
    pub fn length(&self) -> f64 {
        self.at.last().copied().unwrap_or(0.0)
    }

    /// The segment index holding arc length `s` (clamped to the polyline).
    fn segment(&self, s: f64) -> usize {
        let i = self.at.partition_point(|&a| a <= s);
        i.clamp(1, self.points.len() - 1) - 1
    }

    /// The point at arc length `s`, clamped to the ends.
    pub fn point_at(&self, s: f64) -> Point {
        let s = s.clamp(0.0, self.length());
        let i = self.segment(s);
        let (a, b) = (self.points[i], self.points[i + 1]);
        let len = self.at[i + 1] - self.at[i];
        let t = if len > 0.0 {
            (s - self.at[i]) / len
        } else {
            0.0
        };
        [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
    }

    /// The heading (radians, counter-clockwise from +x) of the segment at arc length `s`.
    pub fn heading_at(&self, s: f64) -> f64 {
        let i = self.segment(s.clamp(0.0, self.length()));
        let (a, b) = (self.points[i], self.points[i + 1]);
        (b[1] - a[1]).atan2(b[0] - a[0])
    }

    /// Arc lengths `0, ds, 2 ds, …` and the end, with their points.
    pub fn samples(&self, ds: f64) -> Vec<(f64, Point)> {
        let n = (self.length() / ds).ceil().max(1.0) as usize;
        (0..=n)
            .map(|k| {
                let s = (k as f64 * ds).min(self.length());
                (s, self.point_at(s))
            })
            .collect()
    }

    /// The distance from `p` to the nearest point of the polyline.
    pub fn distance_to(&self, p: Point) -> f64 {
        self.points
            .windows(2)
            .map(|w| segment_distance(p, w[0], w[1]))
            .fold(f64::INFINITY, f64::min)
    }

    /// This polyline followed by `next` (its first point joined to this one's last).
    pub fn then(&self, next: &Polyline) -> Polyline {
        let mut points = self.points.clone();
        points.extend_from_slice(&next.points);
        Polyline::new(&points).unwrap_or_else(|_| self.clone())
    }
}

fn segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    dist(p, [a[0] + t * dx, a[1] + t * dy])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arc_length_points_and_headings() {
        let p = Polyline::new(&[[0.0, 0.0], [3.0, 0.0], [3.0, 0.0], [3.0, 4.0]]).unwrap();
        assert_eq!(p.points().len(), 3);
        assert_eq!(p.length(), 7.0);
        assert_eq!(p.point_at(1.5), [1.5, 0.0]);
        assert_eq!(p.point_at(5.0), [3.0, 2.0]);
        assert_eq!(p.point_at(99.0), [3.0, 4.0]);
        assert!((p.heading_at(5.0) - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert_eq!(p.samples(2.0).len(), 5);
        assert_eq!(p.samples(2.0).last().unwrap().0, 7.0);
        assert_eq!(p.distance_to([1.0, -2.0]), 2.0);
        assert_eq!(p.distance_to([5.0, 3.0]), 2.0);
    }

    #[test]
    fn bad_points_are_refused() {
        assert_eq!(Polyline::new(&[[0.0, 0.0]]), Err(PolylineError::TooShort));
        assert_eq!(
            Polyline::new(&[[0.0, 0.0], [0.0, 0.0]]),
            Err(PolylineError::NoLength)
        );
        assert_eq!(
            Polyline::new(&[[0.0, f64::NAN], [1.0, 0.0]]),
            Err(PolylineError::NotFinite)
        );
    }
}
