//! A perspective camera for headless 3D pictures (no GPU).
//!
//! A world point p is taken to camera coordinates by the right-handed look-at frame
//! (x right, y up, the camera looking down −z); its depth is d = −z_cam and it lands on the
//! image at centre + s·(x_cam/d, −y_cam/d), with s = ½·min(width, height)/tan(fov/2): the
//! field of view `fov_y` spans the shorter side of the drawing area. Points with d below
//! [`Camera::near`] are behind the camera: triangles touching them are dropped and polylines
//! are cut there.
//!
//! Lighting is fixed to the camera (a light from the upper left, slightly in front), so a
//! scene looks the same from every side: two-sided Lambert, ambient + (1 − ambient)·|n·l|.

use blossom::glam::{DVec2, DVec3};

/// A perspective camera with a camera-fixed light.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Eye position.
    pub eye: DVec3,
    /// The point looked at (the centre of the picture).
    pub target: DVec3,
    /// The world direction that appears upwards.
    pub up: DVec3,
    /// Vertical (shorter-side) field of view, in degrees.
    pub fov_y_deg: f64,
    /// Light direction in camera coordinates (towards the light; normalised when used).
    pub light: DVec3,
    /// Ambient share of the shading, 0–1.
    pub ambient: f64,
}

impl Camera {
    /// Near distance below which geometry is treated as behind the camera.
    pub const fn near(&self) -> f64 {
        1e-6
    }

    /// A camera on a sphere around `target`: `azimuth_deg` measured in the xy-plane from +x,
    /// `elevation_deg` above it, z up.
    pub fn orbit(
        target: DVec3,
        distance: f64,
        azimuth_deg: f64,
        elevation_deg: f64,
        fov_y_deg: f64,
    ) -> Self {
        let (az, el) = (azimuth_deg.to_radians(), elevation_deg.to_radians());
        let dir = DVec3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin());
        Camera {
            eye: target + dir * distance,
            target,
            up: DVec3::Z,
            fov_y_deg,
            light: DVec3::new(-0.45, 0.6, 1.0),
            ambient: 0.3,
        }
    }

    /// An orbit camera that shows the whole box `[lo, hi]`: aimed at its centre, at the
    /// distance where its bounding sphere just fits the field of view (plus 5 %).
    pub fn fit(lo: DVec3, hi: DVec3, azimuth_deg: f64, elevation_deg: f64) -> Self {
        let fov = 35.0_f64;
        let centre = (lo + hi) * 0.5;
        let radius = ((hi - lo).length() * 0.5).max(1e-9);
        let distance = radius / (fov.to_radians() * 0.5).sin() * 1.05;
        Camera::orbit(centre, distance, azimuth_deg, elevation_deg, fov)
    }

    /// The camera frame (right, up, back) as orthonormal world vectors: the look-at frame
    /// with f = (target − eye)/|·|, right = f × up/|·|, up' = right × f, back = −f.
    pub fn frame(&self) -> [DVec3; 3] {
        let f = (self.target - self.eye).normalize_or(-DVec3::Z);
        let mut right = f.cross(self.up);
        if right.length_squared() < 1e-24 {
            // Looking along `up`: any perpendicular will do.
            right = f.any_orthonormal_vector();
        }
        let right = right.normalize();
        [right, right.cross(f), -f]
    }

    /// The scale s (pixels per unit of x_cam/d) for a drawing area of the given size.
    pub fn pixel_scale(&self, width: f64, height: f64) -> f64 {
        0.5 * width.min(height) / (self.fov_y_deg.to_radians() * 0.5).tan()
    }
}

/// A camera prepared for one drawing area: projects world points to pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraProjector {
    eye: DVec3,
    axes: [DVec3; 3],
    centre: DVec2,
    scale: f64,
    near: f64,
    light: DVec3,
    ambient: f64,
}

impl CameraProjector {
    /// Prepares `camera` for the area with top-left corner `origin` and size `size` (pixels).
    pub fn new(camera: &Camera, origin: DVec2, size: DVec2) -> Self {
        CameraProjector {
            eye: camera.eye,
            axes: camera.frame(),
            centre: origin + size * 0.5,
            scale: camera.pixel_scale(size.x, size.y),
            near: camera.near(),
            light: camera.light.normalize_or(DVec3::Z),
            ambient: camera.ambient.clamp(0.0, 1.0),
        }
    }

    /// The point in camera coordinates.
    pub fn to_camera(&self, p: DVec3) -> DVec3 {
        let d = p - self.eye;
        DVec3::new(
            self.axes[0].dot(d),
            self.axes[1].dot(d),
            self.axes[2].dot(d),
        )
    }

    /// Pixel position and depth of a world point, or `None` behind the camera.
    pub fn project(&self, p: DVec3) -> Option<(DVec2, f64)> {
        self.project_camera(self.to_camera(p))
    }

    /// Pixel position and depth of a point already in camera coordinates.
    pub fn project_camera(&self, c: DVec3) -> Option<(DVec2, f64)> {
        let d = -c.z;
        if d.is_nan() || d < self.near {
            return None;
        }
        let px = self.centre + DVec2::new(c.x / d, -c.y / d) * self.scale;
        Some((px, d))
    }

    /// A world direction (a normal) in camera coordinates.
    pub fn normal_to_camera(&self, n: DVec3) -> DVec3 {
        DVec3::new(
            self.axes[0].dot(n),
            self.axes[1].dot(n),
            self.axes[2].dot(n),
        )
    }

    /// n·l for a unit normal `n` in camera coordinates and the (unit) light direction.
    pub fn light_dot(&self, n: DVec3) -> f64 {
        n.dot(self.light)
    }

    /// The light direction in camera coordinates (unit).
    pub fn light(&self) -> DVec3 {
        self.light
    }

    /// The ambient share of the shading.
    pub fn ambient(&self) -> f64 {
        self.ambient
    }

    /// The camera frame (right, up, back) in world coordinates.
    pub fn axes(&self) -> [DVec3; 3] {
        self.axes
    }

    /// The eye position.
    pub fn eye(&self) -> DVec3 {
        self.eye
    }

    /// Pixels per unit of x_cam/d.
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// The pixel centre of the drawing area.
    pub fn centre(&self) -> DVec2 {
        self.centre
    }

    /// The Lambert factor ambient + (1 − ambient)·|n·l| for a unit normal in camera
    /// coordinates (two-sided; a zero normal gets the ambient share only).
    pub fn lambert_normal(&self, n: DVec3) -> f64 {
        let diffuse = if n.is_finite() {
            n.dot(self.light).abs().min(1.0)
        } else {
            0.0
        };
        self.ambient + (1.0 - self.ambient) * diffuse
    }

    /// The world displacement that moves a point at depth `depth` by `delta` pixels: in the
    /// plane facing the camera, or (with `along_view`) along the viewing direction by the
    /// vertical part of `delta` (an upward drag moves away from the eye).
    pub fn unproject_delta(&self, delta: DVec2, depth: f64, along_view: bool) -> DVec3 {
        let s = depth.max(self.near) / self.scale;
        if along_view {
            -self.axes[2] * (-delta.y) * s
        } else {
            (self.axes[0] * delta.x - self.axes[1] * delta.y) * s
        }
    }

    /// The Lambert factor ambient + (1 − ambient)·|n·l| of a triangle given in camera
    /// coordinates (two-sided; a degenerate triangle gets the ambient share only).
    pub fn lambert(&self, a: DVec3, b: DVec3, c: DVec3) -> f64 {
        let n = (b - a).cross(c - a);
        let len = n.length();
        let diffuse = if len > 0.0 && len.is_finite() {
            (n / len).dot(self.light).abs()
        } else {
            0.0
        };
        self.ambient + (1.0 - self.ambient) * diffuse
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn target_projects_to_centre_and_depth_is_distance() {
        let cam = Camera::orbit(DVec3::new(1.0, 2.0, 3.0), 10.0, 30.0, 20.0, 40.0);
        let p = CameraProjector::new(&cam, DVec2::ZERO, DVec2::new(200.0, 100.0));
        let (px, d) = p.project(cam.target).unwrap();
        assert!((px - DVec2::new(100.0, 50.0)).length() < 1e-9, "{px}");
        assert!((d - 10.0).abs() < 1e-9);
        // A point behind the eye is not projected.
        let behind = cam.eye + (cam.eye - cam.target);
        assert!(p.project(behind).is_none());
    }

    #[test]
    fn field_of_view_spans_the_shorter_side() {
        // Camera on +z looking down at the origin with up = y: the point at the edge of the
        // vertical field of view lands on the top edge of the area.
        let cam = Camera {
            eye: DVec3::new(0.0, 0.0, 5.0),
            target: DVec3::ZERO,
            up: DVec3::Y,
            fov_y_deg: 90.0,
            light: DVec3::Z,
            ambient: 0.2,
        };
        let p = CameraProjector::new(&cam, DVec2::ZERO, DVec2::new(300.0, 100.0));
        // tan(45°) = 1: y = 5 at depth 5 is the top edge, x = 5 is 50 px right of the centre.
        let (top, _) = p.project(DVec3::new(0.0, 5.0, 0.0)).unwrap();
        assert!((top - DVec2::new(150.0, 0.0)).length() < 1e-9, "{top}");
        let (right, _) = p.project(DVec3::new(5.0, 0.0, 0.0)).unwrap();
        assert!((right - DVec2::new(200.0, 50.0)).length() < 1e-9, "{right}");
    }

    #[test]
    fn lambert_is_two_sided_and_bounded() {
        let cam = Camera::orbit(DVec3::ZERO, 3.0, 0.0, 0.0, 40.0);
        let p = CameraProjector::new(&cam, DVec2::ZERO, DVec2::splat(100.0));
        let (a, b, c) = (DVec3::ZERO, DVec3::X, DVec3::Y);
        let f1 = p.lambert(a, b, c);
        let f2 = p.lambert(a, c, b);
        assert_eq!(f1, f2);
        assert!((0.3..=1.0).contains(&f1));
        // Facing the light exactly gives full brightness.
        let l = DVec3::new(-0.45, 0.6, 1.0).normalize();
        let (u, v) = (l.any_orthonormal_pair().0, l.any_orthonormal_pair().1);
        assert!((p.lambert(DVec3::ZERO, u, v) - 1.0).abs() < 1e-12);
        // A degenerate triangle gets the ambient share.
        assert_eq!(p.lambert(a, b, b * 2.0), 0.3);
    }
}
