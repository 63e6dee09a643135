//! The sky dome mesh of the paper (section 3.1): `x = r cosφ sinθ, y = r sinφ, z = r cosφ cosθ`,
//! latitude φ ∈ [0, π/2], longitude θ ∈ [0, 2π), sampled every Δφ and Δθ (15° in the paper:
//! 144 vertices). Unit radius, in the (east, up, north) frame, so θ is the azimuth.
//!
//! The rings share their first vertex with their last (indices wrap), so there is no seam to
//! crack, and the zenith is one vertex closing the top ring with a fan. With `ground`, the mirror
//! image below the horizon is added, closed at the nadir, so looking down shows the ground.

use crate::error::ParamError;

/// Vertex positions and triangle indices.
#[derive(Clone, Debug, PartialEq)]
pub struct DomeMesh {
    /// Unit vectors.
    pub vertices: Vec<[f32; 3]>,
    /// Counter-clockwise seen from the centre.
    pub indices: Vec<u32>,
}

impl DomeMesh {
    /// A dome with latitude and longitude steps in degrees; each must divide its range (90°,
    /// 360°) and be at least 0.5°.
    pub fn new(lat_step_deg: f64, lon_step_deg: f64, ground: bool) -> Result<Self, ParamError> {
        let count = |field: &str, step: f64, range: f64| -> Result<u32, ParamError> {
            let n = range / step;
            if !(step >= 0.5 && step <= range) || (n - n.round()).abs() > 1e-9 {
                return Err(ParamError::Range {
                    field: field.into(),
                    value: format!("{step:?}"),
                    allowed: format!("0.5 <= step <= {range} dividing {range} evenly (degrees)"),
                });
            }
            Ok(n.round() as u32)
        };
        let rings = count("dome.lat_step", lat_step_deg, 90.0)?;
        let columns = count("dome.lon_step", lon_step_deg, 360.0)?;
        let mut mesh = Self {
            vertices: Vec::new(),
            indices: Vec::new(),
        };
        mesh.add_hemisphere(rings, columns, 1.0);
        if ground {
            mesh.add_hemisphere(rings, columns, -1.0);
        }
        Ok(mesh)
    }

    /// Rings at φ = 0, Δφ, … below the pole, then the pole; `side` = 1 up, −1 down.
    fn add_hemisphere(&mut self, rings: u32, columns: u32, side: f32) {
        let base = self.vertices.len() as u32;
        for ring in 0..rings {
            let phi = f64::from(ring) * std::f64::consts::FRAC_PI_2 / f64::from(rings);
            for col in 0..columns {
                let theta = f64::from(col) * std::f64::consts::TAU / f64::from(columns);
                self.vertices.push([
                    (phi.cos() * theta.sin()) as f32,
                    side * phi.sin() as f32,
                    (phi.cos() * theta.cos()) as f32,
                ]);
            }
        }
        let pole = base + rings * columns;
        self.vertices.push([0.0, side, 0.0]);
        let at = |ring: u32, col: u32| base + ring * columns + col % columns;
        let mut tri = |a: u32, b: u32, c: u32| {
            // Wind the lower half the other way, so both face the centre alike.
            if side > 0.0 {
                self.indices.extend([a, b, c]);
            } else {
                self.indices.extend([a, c, b]);
            }
        };
        for ring in 0..rings {
            for col in 0..columns {
                if ring + 1 < rings {
                    let (a, b) = (at(ring, col), at(ring, col + 1));
                    let (c, d) = (at(ring + 1, col), at(ring + 1, col + 1));
                    tri(a, c, b);
                    tri(b, c, d);
                } else {
                    tri(at(ring, col), pole, at(ring, col + 1));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_papers_dome_has_144_vertices_and_a_zenith() {
        let m = DomeMesh::new(15.0, 15.0, false).unwrap();
        // (360/15)·(90/15) = 144 ring vertices, plus the zenith.
        assert_eq!(m.vertices.len(), 144 + 1);
        // 5 bands of 24 quads, and a 24-triangle fan at the top.
        assert_eq!(m.indices.len(), 3 * (5 * 24 * 2 + 24));
        let g = DomeMesh::new(10.0, 5.0, true).unwrap();
        assert_eq!(g.vertices.len(), 2 * (9 * 72 + 1));
        assert_eq!(g.indices.len(), 2 * 3 * (8 * 72 * 2 + 72));
    }

    #[test]
    fn every_vertex_is_on_the_unit_sphere_and_every_index_valid() {
        let m = DomeMesh::new(7.5, 12.0, true).unwrap();
        for v in &m.vertices {
            let r = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            assert!((r - 1.0).abs() < 1e-6);
        }
        assert!(m.indices.iter().all(|&i| (i as usize) < m.vertices.len()));
    }

    #[test]
    fn the_dome_covers_the_hemisphere_without_gaps() {
        // Closed surface: every edge is shared by exactly two triangles (no crack at the seam,
        // no hole at the pole), and the solid angle of the triangles approaches 2π.
        let m = DomeMesh::new(15.0, 15.0, false).unwrap();
        let mut edges = std::collections::HashMap::new();
        for t in m.indices.chunks(3) {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                *edges.entry((a.min(b), a.max(b))).or_insert(0) += 1;
            }
        }
        let boundary = edges.values().filter(|&&n| n == 1).count();
        assert_eq!(boundary, 24, "only the horizon ring is open");
        assert!(edges.values().all(|&n| n <= 2));
        let fine = DomeMesh::new(1.0, 1.0, false).unwrap();
        let solid: f64 = fine
            .indices
            .chunks(3)
            .map(|t| {
                let p = |i: u32| glam::DVec3::from(fine.vertices[i as usize].map(f64::from));
                let (a, b, c) = (p(t[0]), p(t[1]), p(t[2]));
                // Van Oosterom–Strackee solid angle of a triangle seen from the centre.
                let num = a.dot(b.cross(c)).abs();
                let den = 1.0 + a.dot(b) + b.dot(c) + c.dot(a);
                2.0 * num.atan2(den)
            })
            .sum();
        assert!(
            (solid / (2.0 * std::f64::consts::PI) - 1.0).abs() < 1e-3,
            "{solid}"
        );
    }

    #[test]
    fn bad_steps_are_rejected() {
        assert!(DomeMesh::new(7.0, 15.0, false)
            .unwrap_err()
            .to_string()
            .contains("dome.lat_step"));
        assert!(DomeMesh::new(15.0, 0.0, false)
            .unwrap_err()
            .to_string()
            .contains("dome.lon_step"));
        assert!(DomeMesh::new(f64::NAN, 15.0, false).is_err());
    }
}
