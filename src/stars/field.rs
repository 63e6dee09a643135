//! The stars packed for the GPU's sprites (`shaders/frame/sprites.wgsl`), and
//! [`star_light`], the f64 mirror of what they draw, with the grid that finds the stars near a
//! pixel for it.

use std::sync::OnceLock;

use glam::{DMat3, DVec2, DVec3};

use super::{apparent, catalogue, raise, Star};

/// A star as a box this many pixels wide on the screen.
pub const PSF_WIDTH: f64 = 1.5;
/// Cells per side of the mirror's grid (an octahedral map).
pub const CELLS: u32 = 512;
/// The largest pixel (degrees across) whose every star the mirror's grid finds: a 70° view at
/// least 280 pixels high. (The GPU's sprites have no such limit.)
pub const MAX_PIXEL_DEG: f64 = 0.25;
/// How near (the cosine) a point of light must be to a pixel to reach it in the mirror: 3.6°,
/// a box of [`PSF_WIDTH`] pixels of up to 1°.
pub const NEAR: f64 = 0.998;
/// Texels per row of the star table.
pub const TABLE_WIDTH: u32 = 1024;
/// The nearest stars a sprite adds to its own where their boxes meet it (`COMPANIONS` in the
/// shader): a pixel reached by several stars gets them all from each sprite that covers it.
pub const COMPANIONS: usize = 3;
/// How far (rad) a companion may lie: 1°, pixels up to 0.28° across (a box and a pixel on each
/// side, along the diagonal).
pub const COMPANION_REACH: f64 = std::f64::consts::PI / 180.0;
/// Cells per side of the table's coarse grid (an octahedral map, cells of about 11°): the
/// stars of a cell are contiguous in the table, so a view draws only the cells it sees.
pub const SPRITE_CELLS: u32 = 32;

/// A cell of the coarse grid: where its stars lie (a cone about `axis`, ICRS) and which they
/// are (a range of the table).
#[derive(Clone, Debug, PartialEq)]
pub struct SpriteCell {
    /// The cone's axis, a unit vector.
    pub axis: DVec3,
    /// Its half-angle, rad: no star of the cell lies further from the axis.
    pub radius: f64,
    /// The cell's stars in the table.
    pub stars: std::ops::Range<u32>,
}

/// Octahedral map of a unit vector to [−1, 1]².
#[must_use]
pub fn oct_encode(v: DVec3) -> DVec2 {
    let p = DVec2::new(v.x, v.y) / (v.x.abs() + v.y.abs() + v.z.abs());
    if v.z >= 0.0 {
        p
    } else {
        let sign = DVec2::new(1f64.copysign(p.x), 1f64.copysign(p.y));
        (DVec2::ONE - DVec2::new(p.y.abs(), p.x.abs())) * sign
    }
}

/// The inverse of [`oct_encode`].
#[must_use]
pub fn oct_decode(e: DVec2) -> DVec3 {
    let mut v = DVec3::new(e.x, e.y, 1.0 - e.x.abs() - e.y.abs());
    let t = (-v.z).max(0.0);
    v.x += if v.x >= 0.0 { -t } else { t };
    v.y += if v.y >= 0.0 { -t } else { t };
    v.normalize()
}

/// The cell (column, row) of an ICRS direction in an octahedral grid of `cells` per side.
#[must_use]
pub fn cell_of(v: DVec3, cells: u32) -> (u32, u32) {
    let e = oct_encode(v);
    let index = |x: f64| (((x * 0.5 + 0.5) * f64::from(cells)) as u32).min(cells - 1);
    (index(e.x), index(e.y))
}

/// The stars, packed once for the GPU, and the mirror's grid.
pub struct StarField {
    /// Per star of the catalogue, cell by cell of the coarse grid: the ICRS direction's
    /// octahedral coordinates and the 550 nm irradiance as f32 bits, and the 680 and 440 nm
    /// irradiance over the 550 nm one as two 16-bit logarithms ([`pack_ratio`]).
    pub table: Vec<[u32; 4]>,
    /// The coarse grid's cells that hold stars.
    pub sprite_cells: Vec<SpriteCell>,
    /// Per star of the table, the table indices of its [`COMPANIONS`] nearest others within
    /// [`COMPANION_REACH`], nearest first; the table's length (a dark star) where there are
    /// fewer.
    pub companions: Vec<[u32; COMPANIONS]>,
    /// Per cell, row-major: the catalogue indices of the stars whose light can reach a pixel
    /// centred in it.
    cells: Vec<Vec<u32>>,
}

/// Range of [`pack_ratio`]: ratios from 2⁻⁴ to 2⁴ (a 2 000 K star's 440 nm over 550 nm is 0.2,
/// a 40 000 K star's 1.7).
pub const RATIO_STOPS: f64 = 4.0;

/// A colour ratio as 16 bits of its base-2 logarithm over ±[`RATIO_STOPS`] (steps of 1.2·10⁻⁴
/// stops, 0.008 %): no half floats, which not every backend's shaders have.
fn pack_ratio(ratio: f64) -> u32 {
    let x = (ratio.log2() / (2.0 * RATIO_STOPS) + 0.5).clamp(0.0, 1.0);
    (x * 65535.0).round() as u32
}

/// The inverse of [`pack_ratio`] (`unpack_ratio` in `stars.wgsl`).
#[must_use]
pub fn unpack_ratio(bits: u32) -> f64 {
    ((f64::from(bits & 0xffff) / 65535.0 - 0.5) * 2.0 * RATIO_STOPS).exp2()
}

/// How far from a star (rad) a pixel centre can lie and still receive its light, for pixels of
/// [`MAX_PIXEL_DEG`]: half the box and half the pixel, along the diagonal, and 0.2° for the
/// grid's lookup direction (the pixel's refraction undone at its own altitude, not exactly the
/// inverse of the star's near the horizon).
fn reach() -> f64 {
    MAX_PIXEL_DEG.to_radians() * std::f64::consts::SQRT_2 * 0.5 * (PSF_WIDTH + 1.0)
        + 0.2f64.to_radians()
}

impl StarField {
    /// The catalogue, packed and gridded.
    #[must_use]
    pub fn shared() -> &'static Self {
        static FIELD: OnceLock<StarField> = OnceLock::new();
        FIELD.get_or_init(|| Self::new(catalogue()))
    }

    fn new(stars: &[Star]) -> Self {
        let n = CELLS as usize;
        let mut cells: Vec<Vec<u32>> = vec![Vec::new(); n * n];
        let reach = reach();
        // Rings of sample directions around each star, closer than the smallest cell (under a
        // third of a 512-cell map's 0.35° side), mark the cells its light can reach.
        let step = 0.1f64.to_radians();
        let rings = (reach / step).ceil() as usize + 1;
        for (i, star) in stars.iter().enumerate() {
            let s = star.direction();
            let (t1, t2) = s.any_orthonormal_pair();
            let mut reached: Vec<usize> = Vec::new();
            for ring in 0..=rings {
                let r = (ring as f64 * step).min(reach);
                let around = ((std::f64::consts::TAU * r / step).ceil() as usize).max(1);
                for k in 0..around {
                    let phi = std::f64::consts::TAU * k as f64 / around as f64;
                    let p = (s + r.tan() * (phi.cos() * t1 + phi.sin() * t2)).normalize();
                    let (x, y) = cell_of(p, CELLS);
                    reached.push(y as usize * n + x as usize);
                }
            }
            reached.sort_unstable();
            reached.dedup();
            for c in reached {
                cells[c].push(i as u32);
            }
        }
        let (table, sprite_cells) = Self::packed(stars);
        let companions = Self::companions(&table, &sprite_cells);
        Self {
            table,
            sprite_cells,
            companions,
            cells,
        }
    }

    /// Each star's nearest others within [`COMPANION_REACH`], found through the coarse cells.
    fn companions(table: &[[u32; 4]], cells: &[SpriteCell]) -> Vec<[u32; COMPANIONS]> {
        let direction = |t: &[u32; 4]| {
            let [x, y] = [t[0], t[1]].map(|b| f64::from(f32::from_bits(b)));
            oct_decode(DVec2::new(x, y))
        };
        let directions: Vec<DVec3> = table.iter().map(direction).collect();
        let none = table.len() as u32;
        directions
            .iter()
            .enumerate()
            .map(|(i, &d)| {
                let mut near: Vec<(f64, u32)> = cells
                    .iter()
                    .filter(|c| {
                        let reach = (c.radius + COMPANION_REACH).min(std::f64::consts::PI);
                        c.axis.dot(d) >= reach.cos()
                    })
                    .flat_map(|c| c.stars.clone())
                    .filter(|&j| j as usize != i)
                    .map(|j| (directions[j as usize].dot(d), j))
                    .filter(|&(cos, _)| cos >= COMPANION_REACH.cos())
                    .collect();
                near.sort_by(|a, b| b.0.total_cmp(&a.0));
                std::array::from_fn(|k| near.get(k).map_or(none, |n| n.1))
            })
            .collect()
    }

    /// The GPU's star table (`star_table` of the dome's bind group): two texels per star, its
    /// data ([`Self::table`]) and its companions, then a dark star, the companions' filler.
    #[must_use]
    pub fn texels(&self) -> Vec<[u32; 4]> {
        let none = self.table.len() as u32;
        let mut texels: Vec<[u32; 4]> = self
            .table
            .iter()
            .zip(&self.companions)
            .flat_map(|(t, c)| [*t, [c[0], c[1], c[2], 0]])
            .collect();
        texels.extend([[0; 4], [none, none, none, 0]]);
        texels
    }

    /// The table, cell by cell of the coarse grid, and those cells.
    fn packed(stars: &[Star]) -> (Vec<[u32; 4]>, Vec<SpriteCell>) {
        let coarse = |s: &Star| {
            let (x, y) = cell_of(s.direction(), SPRITE_CELLS);
            y * SPRITE_CELLS + x
        };
        let mut order: Vec<&Star> = stars.iter().collect();
        order.sort_by_key(|s| coarse(s));
        let table = order
            .iter()
            .map(|star| {
                let e = star.irradiance();
                let oct = oct_encode(star.direction());
                [
                    (oct.x as f32).to_bits(),
                    (oct.y as f32).to_bits(),
                    (e[1] as f32).to_bits(),
                    pack_ratio(e[0] / e[1]) | (pack_ratio(e[2] / e[1]) << 16),
                ]
            })
            .collect();
        let mut sprite_cells = Vec::new();
        let mut start = 0;
        for run in order.chunk_by(|a, b| coarse(a) == coarse(b)) {
            let axis = run.iter().map(|s| s.direction()).sum::<DVec3>().normalize();
            let radius = run
                .iter()
                .map(|s| axis.dot(s.direction()).clamp(-1.0, 1.0).acos())
                .fold(0.0, f64::max);
            let end = start + run.len() as u32;
            sprite_cells.push(SpriteCell {
                axis,
                radius,
                stars: start..end,
            });
            start = end;
        }
        (table, sprite_cells)
    }

    /// The GPU table's rows (of [`TABLE_WIDTH`] texels).
    #[must_use]
    pub fn table_rows(&self) -> u32 {
        (2 * (self.table.len() as u32 + 1)).div_ceil(TABLE_WIDTH)
    }

    /// The stars (catalogue indices) whose light can reach a pixel centred on ICRS direction
    /// `v`.
    pub fn candidates(&self, v: DVec3) -> impl Iterator<Item = usize> + '_ {
        let (x, y) = cell_of(v, CELLS);
        self.cells[(y * CELLS + x) as usize]
            .iter()
            .map(|&i| i as usize)
    }
}

/// The share of a box of [`PSF_WIDTH`] pixels centred `u` pixels from a pixel's centre that
/// falls on the pixel, along one axis.
fn box_share(u: f64) -> f64 {
    let w = 0.5 * PSF_WIDTH;
    ((0.5f64).min(u + w) - (-0.5f64).max(u - w)).max(0.0) / PSF_WIDTH
}

/// The radiance of the stars and of `planets` (ICRS direction, irradiance) above the atmosphere
/// (W·m⁻²·sr⁻¹·nm⁻¹) in the pixel whose centre looks along `view` and whose neighbours to the
/// right and below look `dx` and `dy` further (east, up, north, as seen), with the ICRS frame at
/// `icrs_from_enu`: the f64 mirror of the GPU's star sprites (`shaders/frame/sprites.wgsl`). Each point
/// is seen where refraction raises it ([`apparent`]); its offset from the pixel's centre, taken
/// to pixels through the pixel's steps, places its box of [`PSF_WIDTH`] pixels (the GPU
/// projects it exactly: the two agree to second order in the box's size), and the radiance is
/// spread over the pixel's solid angle.
#[must_use]
pub fn star_light(
    icrs_from_enu: DMat3,
    view: DVec3,
    dx: DVec3,
    dy: DVec3,
    planets: &[(DVec3, [f64; 3])],
) -> [f64; 3] {
    let field = StarField::shared();
    let stars = catalogue();
    let g = [dx.dot(dx), dx.dot(dy), dy.dot(dy)];
    let det = g[0] * g[2] - g[1] * g[1];
    let solid_angle = dx.cross(dy).length();
    if det <= 0.0 || solid_angle <= 0.0 {
        return [0.0; 3];
    }
    let enu_from_icrs = icrs_from_enu.transpose();
    let mut total = [0.0; 3];
    let mut add = |direction: DVec3, e: [f64; 3]| {
        let seen = apparent(enu_from_icrs * direction);
        let d = seen - view;
        let (r0, r1) = (dx.dot(d), dy.dot(d));
        let a = (g[2] * r0 - g[1] * r1) / det;
        let b = (g[0] * r1 - g[1] * r0) / det;
        // Only a point near the pixel: the offset's projection on the pixel's plane is small
        // near the antipode too.
        let ahead = if seen.dot(view) > NEAR { 1.0 } else { 0.0 };
        let share = ahead * box_share(a) * box_share(b);
        for c in 0..3 {
            total[c] += e[c] * share / solid_angle;
        }
    };
    for &(direction, e) in planets {
        add(direction, e);
    }
    for i in field.candidates(icrs_from_enu * raise(view, -1.0)) {
        add(stars[i].direction(), stars[i].irradiance());
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn octahedral_map_round_trips() {
        for s in catalogue().iter().step_by(97) {
            let v = s.direction();
            assert!((oct_decode(oct_encode(v)) - v).length() < 1e-12);
        }
    }

    #[test]
    fn colour_ratios_pack_to_their_stated_precision() {
        for ratio in [0.07, 0.2, 0.5, 1.0, 1.7, 3.0, 14.0] {
            let back = unpack_ratio(pack_ratio(ratio));
            assert!((back / ratio - 1.0).abs() < 1e-4, "{ratio}: {back}");
        }
    }

    #[test]
    fn a_box_shares_itself_out_whole() {
        // The shares of all pixels a box overlaps sum to 1 wherever its centre lies.
        for k in 0..20 {
            let u = f64::from(k) * 0.05 - 0.5;
            let sum: f64 = (-3..=3).map(|p| box_share(u + f64::from(p))).sum();
            assert!((sum - 1.0).abs() < 1e-12, "{u}: {sum}");
        }
    }

    #[test]
    fn the_coarse_cells_hold_the_table_in_order_within_their_cones() {
        let field = StarField::shared();
        let mut next = 0;
        for cell in &field.sprite_cells {
            assert_eq!(cell.stars.start, next);
            for t in &field.table[cell.stars.start as usize..cell.stars.end as usize] {
                let [x, y] = [t[0], t[1]].map(|b| f64::from(f32::from_bits(b)));
                let d = oct_decode(DVec2::new(x, y));
                // 1e-6 rad: the table's f32 coordinates.
                assert!(cell.axis.dot(d) >= (cell.radius + 1e-6).cos(), "{cell:?}");
            }
            next = cell.stars.end;
        }
        assert_eq!(next as usize, catalogue().len());
    }

    #[test]
    fn companions_are_the_nearest_within_reach() {
        let field = StarField::shared();
        let none = field.table.len() as u32;
        let d = |i: u32| {
            let t = field.table[i as usize];
            let [x, y] = [t[0], t[1]].map(|b| f64::from(f32::from_bits(b)));
            oct_decode(DVec2::new(x, y))
        };
        // Brute force over every star for a sample of them.
        for i in (0..field.table.len() as u32).step_by(37) {
            let mut near: Vec<(f64, u32)> = (0..none)
                .filter(|&j| j != i)
                .map(|j| (d(i).dot(d(j)), j))
                .filter(|&(c, _)| c >= COMPANION_REACH.cos())
                .collect();
            near.sort_by(|a, b| b.0.total_cmp(&a.0));
            let want: [u32; COMPANIONS] =
                std::array::from_fn(|k| near.get(k).map_or(none, |n| n.1));
            assert_eq!(field.companions[i as usize], want, "star {i}");
        }
        // The Hyades' θ¹ and θ² Tauri (HIP 20885, 20894), 5.6′ apart, list each other.
        let at = |hip: u32| {
            let s = catalogue().iter().find(|s| s.hip == hip).unwrap().direction();
            (0..none).find(|&i| (d(i) - s).length() < 1e-6).unwrap()
        };
        let (a, b) = (at(20885), at(20894));
        assert!(field.companions[a as usize].contains(&b));
        assert!(field.companions[b as usize].contains(&a));
    }

    #[test]
    fn every_star_is_in_its_own_cell() {
        let field = StarField::shared();
        for (i, s) in catalogue().iter().enumerate() {
            assert!(
                field.candidates(s.direction()).any(|j| j == i),
                "HIP {} missing from its cell",
                s.hip
            );
        }
    }
}
