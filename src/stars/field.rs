//! The grid that lets the dome's fragment shader find the few stars near a pixel, the stars
//! packed for it, and [`star_light`], the f64 mirror of `shaders/common/stars.wgsl`.

use std::sync::OnceLock;

use glam::{DMat3, DVec2, DVec3};

use super::{catalogue, raise, Star};

/// A star as a box this many pixels wide on the screen.
pub const PSF_WIDTH: f64 = 1.5;
/// Cells per side of the grid's octahedral map.
pub const CELLS: u32 = 512;
/// Stars a cell lists at most.
pub const SLOTS: usize = 4;
/// The largest pixel (degrees across) whose every star the grid finds: a 70° view at least 280
/// pixels high. Coarser pixels near a cell's edge can miss a star's light.
pub const MAX_PIXEL_DEG: f64 = 0.25;
/// How near (the cosine) a point of light must be to a pixel to reach it: 3.6°, a box of
/// [`PSF_WIDTH`] pixels of up to 1°.
pub const NEAR: f64 = 0.998;
/// Texels per row of the star table.
pub const TABLE_WIDTH: u32 = 1024;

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

/// The grid cell (column, row) of an ICRS direction.
#[must_use]
pub fn cell_of(v: DVec3) -> (u32, u32) {
    let e = oct_encode(v);
    let index = |x: f64| (((x * 0.5 + 0.5) * f64::from(CELLS)) as u32).min(CELLS - 1);
    (index(e.x), index(e.y))
}

/// The grid, built once: the stars packed for the GPU and each cell's slots.
pub struct StarField {
    /// Per star (index 0 is a dark placeholder for empty slots): the ICRS direction's octahedral
    /// coordinates and the 550 nm irradiance as f32 bits, and the 680 and 440 nm irradiance
    /// over the 550 nm one as two 16-bit logarithms ([`pack_ratio`]).
    pub table: Vec<[u32; 4]>,
    /// Per cell, row-major: the table indices of its stars, 0 for an empty slot.
    pub cells: Vec<[u32; 4]>,
    /// The share of the star-cell pairs' irradiance left out of cells that had more than
    /// [`SLOTS`] stars (the faintest there): what a pixel in such a cell can miss.
    pub dropped: f64,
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
/// [`MAX_PIXEL_DEG`]: half the box and half the pixel, along the diagonal.
fn reach() -> f64 {
    (MAX_PIXEL_DEG.to_radians()) * std::f64::consts::SQRT_2 * 0.5 * (PSF_WIDTH + 1.0)
}

impl StarField {
    /// The grid of the catalogue.
    #[must_use]
    pub fn shared() -> &'static Self {
        static FIELD: OnceLock<StarField> = OnceLock::new();
        FIELD.get_or_init(|| Self::new(catalogue()))
    }

    fn new(stars: &[Star]) -> Self {
        let mut table = vec![[0u32; 4]];
        let n = CELLS as usize;
        let mut lists: Vec<Vec<(f64, u32)>> = vec![Vec::new(); n * n];
        let reach = reach();
        // Rings of sample directions around each star, closer than the smallest cell (under a
        // third of a 512-cell map's 0.35° side), mark the cells its light can reach.
        let step = 0.1f64.to_radians();
        let rings = (reach / step).ceil() as usize + 1;
        for (i, star) in stars.iter().enumerate() {
            let s = star.direction();
            let e = star.irradiance();
            let oct = oct_encode(s);
            table.push([
                (oct.x as f32).to_bits(),
                (oct.y as f32).to_bits(),
                (e[1] as f32).to_bits(),
                pack_ratio(e[0] / e[1]) | (pack_ratio(e[2] / e[1]) << 16),
            ]);
            let index = i as u32 + 1;
            let (t1, t2) = s.any_orthonormal_pair();
            let mut cells: Vec<usize> = Vec::new();
            for ring in 0..=rings {
                let r = (ring as f64 * step).min(reach);
                let around = ((std::f64::consts::TAU * r / step).ceil() as usize).max(1);
                for k in 0..around {
                    let phi = std::f64::consts::TAU * k as f64 / around as f64;
                    let p = (s + r.tan() * (phi.cos() * t1 + phi.sin() * t2)).normalize();
                    let (x, y) = cell_of(p);
                    cells.push(y as usize * n + x as usize);
                }
            }
            cells.sort_unstable();
            cells.dedup();
            for c in cells {
                lists[c].push((e[1], index));
            }
        }
        let (mut all, mut left_out) = (0.0, 0.0);
        let cells = lists
            .into_iter()
            .map(|mut list| {
                list.sort_by(|a, b| b.0.total_cmp(&a.0));
                all += list.iter().map(|s| s.0).sum::<f64>();
                left_out += list.iter().skip(SLOTS).map(|s| s.0).sum::<f64>();
                std::array::from_fn(|k| list.get(k).map_or(0, |s| s.1))
            })
            .collect();
        Self {
            table,
            cells,
            dropped: left_out / all,
        }
    }

    /// The table's rows (of [`TABLE_WIDTH`] texels).
    #[must_use]
    pub fn table_rows(&self) -> u32 {
        (self.table.len() as u32).div_ceil(TABLE_WIDTH)
    }

    /// The stars (catalogue indices) the cell of ICRS direction `v` lists.
    pub fn candidates(&self, v: DVec3) -> impl Iterator<Item = usize> + '_ {
        let (x, y) = cell_of(v);
        self.cells[(y * CELLS + x) as usize]
            .into_iter()
            .filter(|&i| i > 0)
            .map(|i| i as usize - 1)
    }
}

/// The share of a box of [`PSF_WIDTH`] pixels centred `u` pixels from a pixel's centre that
/// falls on the pixel, along one axis.
fn box_share(u: f64) -> f64 {
    let w = 0.5 * PSF_WIDTH;
    ((0.5f64).min(u + w) - (-0.5f64).max(u - w)).max(0.0) / PSF_WIDTH
}

/// The radiance of the stars and of `planets` (ICRS direction, irradiance) above the atmosphere
/// (W·m⁻²·sr⁻¹·nm⁻¹) in the pixel whose centre looks
/// along `view` and whose neighbours to the right and below look `dx` and `dy` further (east,
/// up, north, as seen), with the ICRS frame at `icrs_from_enu`. The f64 mirror of `star_light`
/// in `shaders/common/stars.wgsl`, with the same stars from the same cell: the footprint is
/// taken into the catalogue's frame with refraction undone (the GPU's derivatives of that
/// direction, here central differences), the radiance spread over the pixel's solid angle as
/// seen.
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
    let sky = |v: DVec3| icrs_from_enu * raise(v.normalize(), -1.0);
    let (v, dx_s, dy_s) = (
        sky(view),
        sky(view + 0.5 * dx) - sky(view - 0.5 * dx),
        sky(view + 0.5 * dy) - sky(view - 0.5 * dy),
    );
    let g = [dx_s.dot(dx_s), dx_s.dot(dy_s), dy_s.dot(dy_s)];
    let det = g[0] * g[2] - g[1] * g[1];
    let solid_angle = dx.cross(dy).length();
    if det <= 0.0 || solid_angle <= 0.0 {
        return [0.0; 3];
    }
    let mut total = [0.0; 3];
    let mut add = |direction: DVec3, e: [f64; 3]| {
        let d = direction - v;
        let (r0, r1) = (dx_s.dot(d), dy_s.dot(d));
        let a = (g[2] * r0 - g[1] * r1) / det;
        let b = (g[0] * r1 - g[1] * r0) / det;
        // Only a point within NEAR of the pixel: the offset's projection on the pixel's plane is
        // small near the antipode too.
        let ahead = if direction.dot(v) > NEAR { 1.0 } else { 0.0 };
        let share = ahead * box_share(a) * box_share(b);
        for c in 0..3 {
            total[c] += e[c] * share / solid_angle;
        }
    };
    for &(direction, e) in planets {
        add(direction, e);
    }
    for i in field.candidates(v) {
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
    fn every_star_is_in_its_own_cell_and_few_are_dropped() {
        let field = StarField::shared();
        let stars = catalogue();
        for (i, s) in stars.iter().enumerate() {
            let listed: Vec<usize> = field.candidates(s.direction()).collect();
            // Left out only by a full cell of brighter stars.
            let crowded = listed.len() == SLOTS && listed.iter().all(|&j| stars[j].v <= s.v);
            assert!(
                listed.contains(&i) || crowded,
                "HIP {} missing from its cell",
                s.hip
            );
        }
        // Crowded cells (the Pleiades, the Milky Way) drop their faintest: at most 0.2 % of the
        // light.
        assert!(field.dropped < 0.002, "{}", field.dropped);
    }
}
