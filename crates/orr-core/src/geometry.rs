//! Rays, the table plane, rigid transforms, and builders for the cue sources the paper used.
//!
//! The table frame: origin at one corner of the object placement area, x along its width, y along its depth,
//! z up, the surface at z = 0; metres and radians throughout.

use std::f64::consts::FRAC_PI_2;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::CueError;

/// Why a cue does not land on the table. Not an error: a person who looks up at the robot or
/// points past the table is the most ordinary moment of an interaction. Observing such a cue
/// leaves the recogniser as it was.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Miss {
    /// The ray runs (nearly) parallel to the table and never meets it.
    Parallel {
        /// z component of the direction.
        direction_z: f64,
    },
    /// The ray points away from the table (the plane lies behind its origin), e.g. a head looking up.
    Away {
        /// Height of the origin above the table, metres.
        origin_z_m: f64,
        /// z component of the direction.
        direction_z: f64,
    },
    /// The hit point lies farther off the table than the configured margin.
    OffTable {
        /// Hit x, metres.
        x_m: f64,
        /// Hit y, metres.
        y_m: f64,
        /// Allowed margin, metres.
        margin_m: f64,
        /// Table width, metres.
        width_m: f64,
        /// Table depth, metres.
        depth_m: f64,
    },
}

impl Miss {
    /// The reason's snake_case name, the same as the daemon's reject reason: `"ray_parallel"`,
    /// `"ray_away"` or `"off_table"`.
    #[must_use]
    pub const fn reason(&self) -> &'static str {
        match self {
            Self::Parallel { .. } => "ray_parallel",
            Self::Away { .. } => "ray_away",
            Self::OffTable { .. } => "off_table",
        }
    }
}

impl std::fmt::Display for Miss {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Self::Parallel { direction_z } => {
                write!(f, "ray is parallel to the table (direction z = {direction_z:e}) and never meets it")
            }
            Self::Away { origin_z_m, direction_z } => {
                write!(f, "ray points away from the table: origin z = {origin_z_m} m, direction z = {direction_z}")
            }
            Self::OffTable { x_m, y_m, margin_m, width_m, depth_m } => write!(
                f,
                "hit point ({x_m:.3}, {y_m:.3}) m is more than {margin_m} m off the {width_m} m x {depth_m} m table"
            ),
        }
    }
}

/// Directions shorter than this (in whatever length unit they carry) count as zero.
pub const MIN_DIRECTION_NORM: f64 = 1e-9;

/// Rays whose direction makes a smaller angle with the table than this (radians) count as parallel to it.
pub const MIN_INCIDENCE_RAD: f64 = 1e-6;

/// A half-line: `origin + t * direction` for `t >= 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    /// Start point, metres.
    pub origin: Point3<f64>,
    /// Direction (any non-zero length).
    pub direction: Vector3<f64>,
}

/// Where a ray meets the table plane `z = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    /// Hit point x, metres (table frame).
    pub x_m: f64,
    /// Hit point y, metres (table frame).
    pub y_m: f64,
    /// Distance from the ray's origin to the hit point, metres.
    pub distance_m: f64,
    /// Angle between the ray and the table plane, radians (pi/2 = straight down).
    pub incidence_rad: f64,
}

impl Ray {
    /// A ray; errors for non-finite values or a zero direction.
    ///
    /// # Errors
    /// [`CueError::NonFinite`] or [`CueError::ZeroDirection`].
    pub fn new(origin: [f64; 3], direction: [f64; 3]) -> Result<Self, CueError> {
        for (name, v) in [("origin", origin), ("direction", direction)] {
            if let Some(x) = v.iter().find(|x| !x.is_finite()) {
                return Err(CueError::NonFinite { field: name, value: *x });
            }
        }
        let direction = Vector3::from(direction);
        if direction.norm() < MIN_DIRECTION_NORM {
            return Err(CueError::ZeroDirection { norm: direction.norm() });
        }
        Ok(Self { origin: Point3::from(origin), direction })
    }

    /// The ray in another frame: `to_from_this * ray`.
    pub fn transformed(&self, to_from_this: &Isometry3<f64>) -> Ray {
        Ray { origin: to_from_this * self.origin, direction: to_from_this * self.direction }
    }

    /// Intersection with the table plane `z = 0`.
    ///
    /// # Errors
    /// [`Miss::Parallel`] when the ray runs (nearly) parallel to the table, [`Miss::Away`] when it points away
    /// from it (the plane lies behind the origin, e.g. a head looking up).
    pub fn hit_table(&self) -> Result<Hit, Miss> {
        let norm = self.direction.norm();
        let d = if norm.is_finite() {
            self.direction / norm
        } else {
            // The norm of a huge direction (any component beyond ~1e154) overflows: scale it down first, so that
            // only its direction counts (dividing by the norm above is what `normalize` does, bit for bit).
            let scaled = self.direction / self.direction.amax();
            scaled / scaled.norm()
        };
        let incidence_rad = d.z.abs().asin();
        if incidence_rad < MIN_INCIDENCE_RAD {
            return Err(Miss::Parallel { direction_z: self.direction.z });
        }
        let t = -self.origin.z / d.z;
        if t < 0.0 {
            return Err(Miss::Away { origin_z_m: self.origin.z, direction_z: self.direction.z });
        }
        let p = self.origin + d * t;
        Ok(Hit { x_m: p.x, y_m: p.y, distance_m: t, incidence_rad })
    }
}

/// A rigid transform given as a translation and a rotation (roll, pitch, yaw about x, y, z; applied as
/// `R = Rz(yaw) Ry(pitch) Rx(roll)`), e.g. `table_from_camera`: a point in the camera frame maps to the table frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RigidTransform {
    /// Translation, metres.
    pub translation_m: [f64; 3],
    /// Rotation as roll, pitch, yaw, radians.
    pub rotation_rpy_rad: [f64; 3],
}

impl Default for RigidTransform {
    fn default() -> Self {
        Self { translation_m: [0.0; 3], rotation_rpy_rad: [0.0; 3] }
    }
}

impl RigidTransform {
    /// The transform as a nalgebra isometry.
    pub fn isometry(&self) -> Isometry3<f64> {
        let [x, y, z] = self.translation_m;
        let [roll, pitch, yaw] = self.rotation_rpy_rad;
        Isometry3::from_parts(Translation3::new(x, y, z), UnitQuaternion::from_euler_angles(roll, pitch, yaw))
    }
}

/// The pointing ray of the paper (Sec. IV-C1): from the elbow through the wrist, starting at the wrist.
///
/// # Errors
/// [`CueError::NonFinite`] for non-finite keypoints, [`CueError::ZeroDirection`] when elbow and wrist coincide.
pub fn pointing_ray(elbow: [f64; 3], wrist: [f64; 3]) -> Result<Ray, CueError> {
    let direction = [wrist[0] - elbow[0], wrist[1] - elbow[1], wrist[2] - elbow[2]];
    if let Some(x) = elbow.iter().chain(&wrist).find(|x| !x.is_finite()) {
        return Err(CueError::NonFinite { field: "keypoint", value: *x });
    }
    Ray::new(wrist, direction)
}

/// The gaze ray from a head pose as a head-pose network like HopeNet reports it, in the camera frame.
///
/// Camera frame: OpenCV's (x right, y down, z forward out of the lens). With yaw = pitch = 0 the face looks
/// straight into the camera (direction -z). As HopeNet's own `draw_axis` draws its face axis: positive yaw turns
/// the face toward the image's left (-x), positive pitch tilts it up (-y); roll turns about the viewing axis and
/// does not move the gaze. So `direction = (-sin yaw, -cos yaw sin pitch, -cos yaw cos pitch)`. HopeNet outputs
/// degrees: convert with `to_radians()`. Map the ray to the table with `table_from_camera`.
///
/// # Errors
/// [`CueError::NonFinite`] for a non-finite position or angle.
pub fn gaze_ray_from_head_pose(head_m: [f64; 3], yaw_rad: f64, pitch_rad: f64, roll_rad: f64) -> Result<Ray, CueError> {
    if let Some(x) = [yaw_rad, pitch_rad, roll_rad].iter().find(|x| !x.is_finite()) {
        return Err(CueError::NonFinite { field: "head_pose", value: *x });
    }
    let direction = [-yaw_rad.sin(), -yaw_rad.cos() * pitch_rad.sin(), -yaw_rad.cos() * pitch_rad.cos()];
    Ray::new(head_m, direction)
}

/// Variance of a hit point (m^2, isotropic) from the ray's angular noise, length and incidence.
///
/// An angular error `sigma` moves the hit by `L sigma` across the ray and by `L sigma / sin(incidence)` along its
/// footprint; the isotropic variance is the mean of the two axes' variances, so a far, grazing ray is trusted less
/// than a near, steep one.
pub fn derived_variance_m2(angular_sigma_rad: f64, hit: &Hit) -> f64 {
    let across = hit.distance_m * angular_sigma_rad;
    let along = across / hit.incidence_rad.sin().max(MIN_INCIDENCE_RAD);
    0.5 * (across * across + along * along)
}

/// Undoes a head's undershoot: heads turn only part of the way from where the person looks at rest toward what
/// they look at (the eyes do the rest), so a head-pose ray falls between the two. With `rest_m` the point looked
/// at at rest (the robot's face, table frame) and `gain` the inverse of that share, the ray's yaw and pitch away
/// from the direction to `rest_m` (seen from the ray's origin) are multiplied by `gain`. `gain = 1` returns the
/// ray unchanged. Yaw is measured about z from +y, pitch is the elevation; both are continuous for rays that
/// look across the table (yaw within +-180 deg of +y without crossing -y).
pub fn compensate_undershoot(ray: &Ray, rest_m: [f64; 3], gain: f64) -> Ray {
    if gain == 1.0 {
        return *ray;
    }
    let yaw_pitch = |d: Vector3<f64>| ((-d.x).atan2(d.y), d.z.atan2(d.x.hypot(d.y)));
    let (rest_yaw, rest_pitch) = yaw_pitch(Point3::from(rest_m) - ray.origin);
    let (yaw, pitch) = yaw_pitch(ray.direction);
    let yaw = rest_yaw + gain * (yaw - rest_yaw);
    let pitch = (rest_pitch + gain * (pitch - rest_pitch)).clamp(-FRAC_PI_2, FRAC_PI_2);
    let (sy, cy) = yaw.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    Ray { origin: ray.origin, direction: Vector3::new(-sy * cp, cy * cp, sp) }
}
