//! The camera: a direction (azimuth from north through east, elevation above the horizon), a
//! vertical field of view and an aspect ratio. It sits at the centre of the dome.

use glam::{Mat4, Vec3};

use crate::error::ParamError;

/// Where the camera looks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Azimuth of the view direction, degrees from north through east.
    pub azimuth: f32,
    /// Elevation of the view direction above the horizon, degrees (−90 to 90).
    pub elevation: f32,
    /// Vertical field of view, degrees (1 to 170).
    pub fov_y: f32,
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
}

impl Camera {
    /// Checks the angles.
    pub fn validate(&self) -> Result<(), ParamError> {
        let bad = |field: &str, v: f32, allowed: &str| ParamError::Range {
            field: field.into(),
            value: format!("{v:?}"),
            allowed: allowed.into(),
        };
        if !(-90.0..=90.0).contains(&self.elevation) {
            return Err(bad(
                "camera.elevation",
                self.elevation,
                "-90 <= x <= 90 (degrees)",
            ));
        }
        if !(1.0..=170.0).contains(&self.fov_y) {
            return Err(bad("camera.fov", self.fov_y, "1 <= x <= 170 (degrees)"));
        }
        let aspect = self.aspect();
        if self.width == 0 || self.height == 0 || !(1e-2..=1e2).contains(&aspect) {
            return Err(ParamError::Range {
                field: "camera.size".into(),
                value: format!("{}x{}", self.width, self.height),
                allowed: "non-zero, with an aspect ratio from 1:100 to 100:1".into(),
            });
        }
        if !self.azimuth.is_finite() {
            return Err(bad(
                "camera.azimuth",
                self.azimuth,
                "a finite number of degrees",
            ));
        }
        Ok(())
    }

    /// Width over height.
    #[must_use]
    pub fn aspect(&self) -> f32 {
        self.width as f32 / self.height.max(1) as f32
    }

    /// The unit view direction in the (east, up, north) frame.
    #[must_use]
    pub fn forward(&self) -> Vec3 {
        let (az, el) = (self.azimuth.to_radians(), self.elevation.to_radians());
        Vec3::new(az.sin() * el.cos(), el.sin(), az.cos() * el.cos())
    }

    /// Rotation-only view and projection. The (east, up, north) frame is left-handed (east × up
    /// points south), so the left-handed look-to keeps east on the right when facing north.
    #[must_use]
    pub fn view_proj(&self) -> Mat4 {
        let f = self.forward();
        // Straight up or down, "up" cannot be the world's up: use north.
        let up = if f.y.abs() > 0.999 { Vec3::Z } else { Vec3::Y };
        let view = Mat4::look_to_lh(Vec3::ZERO, f, up);
        Mat4::perspective_lh(self.fov_y.to_radians(), self.aspect(), 0.01, 10.0) * view
    }
}

/// One view of the sky as the host's camera sees it: the rotation from the sky's (east, up,
/// north) frame to clip space, and the viewport's size in pixels. Build it from the host's own
/// view and projection ([`Self::from_host`], any handedness, roll, off-axis or jittered
/// projection, standard or reverse Z) or from the convenience [`Camera`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SkyView {
    /// (east, up, north) directions → clip space; its translation is ignored (the sky is at
    /// infinity), and the depth the sky is drawn at is set by [`crate::SkyTarget::reverse_z`].
    pub clip_from_enu: Mat4,
    /// Width and height of the viewport the view is drawn into, pixels: each star is a box 1.5
    /// of its pixels wide.
    pub viewport: [u32; 2],
}

impl SkyView {
    /// A view for no pixels: the passes that shade directions, not a viewport (the probe, the
    /// panorama), whose frames draw no stars.
    pub(crate) const EVERYWHERE: Self = Self {
        clip_from_enu: Mat4::IDENTITY,
        viewport: [1, 1],
    };

    /// Checks that the view can be drawn: a finite, invertible `clip_from_enu` (a viewport of
    /// zero width or height makes an infinite or singular projection) and a viewport of at
    /// least one pixel each way.
    pub fn validate(&self) -> Result<(), ParamError> {
        let m = self.clip_from_enu;
        let det = m.determinant();
        if !m.is_finite() || !det.is_finite() || det == 0.0 {
            return Err(ParamError::Range {
                field: "view.clip_from_enu".into(),
                value: format!("{:?}", m.to_cols_array()),
                allowed: "a finite, invertible matrix (a projection of a viewport with \
                          non-zero width and height)"
                    .into(),
            });
        }
        if self.viewport.contains(&0) {
            return Err(ParamError::Range {
                field: "view.viewport".into(),
                value: format!("{}x{}", self.viewport[0], self.viewport[1]),
                allowed: "at least 1 pixel wide and high".into(),
            });
        }
        Ok(())
    }

    /// The host's camera: `view` (world → view space) and `projection` (view → clip) as the
    /// host renders its scene, `world_from_enu` the rotation that takes the sky's east, up and
    /// north axes to the host's world axes (`Mat3::IDENTITY` for a y-up world whose +x is east
    /// and +z north; a right-handed y-up world with −z north is
    /// `Mat3::from_diagonal(Vec3::new(1.0, 1.0, -1.0))`), and `viewport` the target's width and
    /// height in pixels. The view's translation is dropped: the sky does not move with the
    /// camera.
    #[must_use]
    pub fn from_host(
        view: Mat4,
        projection: Mat4,
        world_from_enu: glam::Mat3,
        viewport: [u32; 2],
    ) -> Self {
        let rotation = Mat4::from_mat3(glam::Mat3::from_mat4(view));
        Self {
            clip_from_enu: projection * rotation * Mat4::from_mat3(world_from_enu),
            viewport,
        }
    }
}

impl From<&Camera> for SkyView {
    fn from(camera: &Camera) -> Self {
        Self {
            clip_from_enu: camera.view_proj(),
            viewport: [camera.width, camera.height],
        }
    }
}
