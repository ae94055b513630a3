//! The truncated-cone rod: D(x) linear from D0 at x = 0 to D1 at x = L, with an
//! optional initial bow of the axis w0(x) = 4 s ξ (1 − ξ), ξ = x/L, in the x–z plane.

use std::f64::consts::PI;

/// Frustum rod in body axes (x along the axis from the small end).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frustum {
    /// L, m.
    pub length: f64,
    /// D0 at x = 0, m.
    pub diameter_small: f64,
    /// D1 at x = L, m.
    pub diameter_large: f64,
    /// Bow s, m (axis offset at mid-length, +z).
    pub bow: f64,
}

impl Frustum {
    /// The paper's profiled rod: L = 98 mm, D = 3 mm at x = 0 and 5 mm at x = L,
    /// straight (the benchmarks' and tests' reference geometry).
    pub const PAPER: Frustum = Frustum {
        length: 0.098,
        diameter_small: 0.003,
        diameter_large: 0.005,
        bow: 0.0,
    };

    /// D(x), m (clamped to the rod's extent).
    pub fn diameter(&self, x: f64) -> f64 {
        let xi = (x / self.length).clamp(0.0, 1.0);
        self.diameter_small + (self.diameter_large - self.diameter_small) * xi
    }

    /// The mean diameter (D0 + D1)/2, m: the length the far field, the extents and
    /// the preset wall spacings of the built-in fluid mesh scale with.
    pub fn mean_diameter(&self) -> f64 {
        0.5 * (self.diameter_small + self.diameter_large)
    }

    /// r(x) = D(x)/2, m.
    pub fn radius(&self, x: f64) -> f64 {
        0.5 * self.diameter(x)
    }

    /// dr/dx (constant).
    pub fn radius_slope(&self) -> f64 {
        0.5 * (self.diameter_large - self.diameter_small) / self.length
    }

    /// A(x) = π D²/4, m².
    pub fn area(&self, x: f64) -> f64 {
        let d = self.diameter(x);
        0.25 * PI * d * d
    }

    /// I(x) = π D⁴/64, m⁴ (second moment of area of the circular section).
    pub fn second_moment(&self, x: f64) -> f64 {
        let d = self.diameter(x);
        PI * d.powi(4) / 64.0
    }

    /// Axis offset w0(x) = 4 s ξ (1 − ξ), m (in z).
    pub fn axis_offset(&self, x: f64) -> f64 {
        let xi = x / self.length;
        4.0 * self.bow * xi * (1.0 - xi)
    }

    /// dw0/dx.
    pub fn axis_slope(&self, x: f64) -> f64 {
        let xi = x / self.length;
        4.0 * self.bow * (1.0 - 2.0 * xi) / self.length
    }

    /// V = π L (D0² + D0 D1 + D1²)/12, m³ (a bow shears sections, volume unchanged).
    pub fn volume(&self) -> f64 {
        let (a, b) = (self.diameter_small, self.diameter_large);
        PI * self.length * (a * a + a * b + b * b) / 12.0
    }

    /// Distance of the centre of mass from the small end, m:
    /// x_c = L (r² + 2 r R + 3 R²) / (4 (r² + r R + R²)) — the paper's L_c (Eq. 2).
    pub fn centroid_x(&self) -> f64 {
        let (r, big) = (self.diameter_small, self.diameter_large);
        self.length * (r * r + 2.0 * r * big + 3.0 * big * big)
            / (4.0 * (r * r + r * big + big * big))
    }

    /// Planform (reference) area S = L (D0 + D1)/2, m².
    pub fn planform_area(&self) -> f64 {
        self.length * self.mean_diameter()
    }

    /// Lateral (conical) surface area π (r + R) √((R − r)² + L²), m².
    pub fn lateral_area(&self) -> f64 {
        let (r, big) = (0.5 * self.diameter_small, 0.5 * self.diameter_large);
        PI * (r + big) * ((big - r).powi(2) + self.length.powi(2)).sqrt()
    }

    /// Area of both flat end faces, m².
    pub fn end_areas(&self) -> f64 {
        self.area(0.0) + self.area(self.length)
    }

    /// Mass for a density ρ, kg.
    pub fn mass(&self, density: f64) -> f64 {
        density * self.volume()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper() -> Frustum {
        Frustum::PAPER
    }

    #[test]
    fn paper_rod_properties_match_reference() {
        let f = paper();
        // docs/references.md: V = 1.2572e-6 m³, mass 9.869 g, L_c = 57.00 mm, S = 3.92e-4 m².
        assert!((f.volume() - 1.2572e-6).abs() < 1e-10);
        assert!((f.mass(7850.0) - 9.869e-3).abs() < 1e-6);
        assert!((f.centroid_x() - 0.057).abs() < 1e-5);
        assert!((f.planform_area() - 3.92e-4).abs() < 1e-12);
    }

    #[test]
    fn centroid_matches_numerical_moment() {
        let f = paper();
        let n = 100_000;
        let dx = f.length / n as f64;
        let (mut m0, mut m1) = (0.0, 0.0);
        for i in 0..n {
            let x = (i as f64 + 0.5) * dx;
            m0 += f.area(x) * dx;
            m1 += f.area(x) * x * dx;
        }
        assert!((m1 / m0 - f.centroid_x()).abs() < 1e-9);
        assert!((m0 - f.volume()).abs() / f.volume() < 1e-8);
    }
}
