//! Ray-plane intersection outcomes, transforms, and the builders for the paper's cue sources.

use orr_core::{
    CueError, Miss, Ray, RigidTransform, compensate_undershoot, derived_variance_m2, gaze_ray_from_head_pose,
    pointing_ray,
};

#[test]
fn a_downward_ray_hits_the_table_where_expected() {
    let hit = Ray::new([0.5, 0.2, 1.0], [0.5, 0.0, -1.0]).unwrap().hit_table().unwrap();
    assert!((hit.x_m - 1.0).abs() < 1e-12 && (hit.y_m - 0.2).abs() < 1e-12);
    assert!((hit.distance_m - 1.25_f64.sqrt()).abs() < 1e-12);
    assert!((hit.incidence_rad - (1.0 / 1.25_f64.sqrt()).asin()).abs() < 1e-12);
}

#[test]
fn parallel_and_away_rays_miss_with_a_reason_zero_and_nan_rays_are_clear_errors() {
    let parallel = Ray::new([0.5, 0.2, 1.0], [1.0, 0.0, 0.0]).unwrap().hit_table().unwrap_err();
    assert!(matches!(parallel, Miss::Parallel { .. }), "{parallel}");
    assert_eq!(parallel.reason(), "ray_parallel");
    let away = Ray::new([0.5, 0.2, 1.0], [0.0, 0.3, 1.0]).unwrap().hit_table().unwrap_err();
    assert_eq!(away, Miss::Away { origin_z_m: 1.0, direction_z: 1.0 });
    assert_eq!(away.to_string(), "ray points away from the table: origin z = 1 m, direction z = 1");
    assert_eq!(away.reason(), "ray_away");
    assert!(matches!(Ray::new([0.0; 3], [0.0; 3]), Err(CueError::ZeroDirection { .. })));
    let nan = Ray::new([0.0, f64::NAN, 0.0], [0.0, 0.0, -1.0]).unwrap_err();
    assert_eq!(nan.to_string(), "origin must be finite, got NaN");
    // A ray from below the table pointing up does meet the plane (t > 0): it is the plane, not the side.
    assert!(Ray::new([0.5, 0.5, -0.1], [0.0, 0.0, 1.0]).unwrap().hit_table().is_ok());
}

#[test]
fn pointing_follows_the_elbow_to_wrist_line_from_the_wrist() {
    let ray = pointing_ray([1.0, -0.2, 0.5], [1.0, 0.0, 0.4]).unwrap();
    assert_eq!(ray.origin.coords.as_slice(), &[1.0, 0.0, 0.4]);
    let hit = ray.hit_table().unwrap();
    assert!((hit.x_m - 1.0).abs() < 1e-12 && (hit.y_m - 0.8).abs() < 1e-12, "{hit:?}");
    assert!(matches!(pointing_ray([1.0; 3], [1.0; 3]), Err(CueError::ZeroDirection { .. })));
}

#[test]
fn head_pose_follows_hopenet_axes_and_signs() {
    let d = |yaw: f64, pitch: f64, roll: f64| gaze_ray_from_head_pose([0.0; 3], yaw, pitch, roll).unwrap().direction;
    let straight = d(0.0, 0.0, 0.0);
    assert!((straight - nalgebra::Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-12, "faces the camera");
    assert!(d(0.3, 0.0, 0.0).x < 0.0, "positive yaw turns toward the image's left");
    assert!(d(0.0, 0.3, 0.0).y < 0.0, "positive pitch tilts up (image y is down)");
    assert_eq!(d(0.2, 0.1, 0.0), d(0.2, 0.1, 0.7), "roll does not move the gaze");
    assert!((d(0.4, -0.3, 0.0).norm() - 1.0).abs() < 1e-12);
}

#[test]
fn a_camera_ray_maps_through_table_from_camera() {
    // Camera 1 m above the table at (1.0, 0.5), looking straight down: camera z = table -z, camera x = table x.
    let t = RigidTransform { translation_m: [1.0, 0.5, 1.0], rotation_rpy_rad: [std::f64::consts::PI, 0.0, 0.0] };
    let ray_cam = Ray::new([0.0, 0.0, 0.0], [0.1, 0.0, 1.0]).unwrap();
    let hit = ray_cam.transformed(&t.isometry()).hit_table().unwrap();
    assert!((hit.x_m - 1.1).abs() < 1e-12 && (hit.y_m - 0.5).abs() < 1e-12, "{hit:?}");
}

#[test]
fn derived_variance_grows_with_distance_and_grazing_incidence() {
    let var = |origin: [f64; 3], dir: [f64; 3]| {
        derived_variance_m2(0.1, &Ray::new(origin, dir).unwrap().hit_table().unwrap())
    };
    let near_steep = var([0.5, 0.5, 0.5], [0.0, 0.0, -1.0]);
    let far_steep = var([0.5, 0.5, 1.5], [0.0, 0.0, -1.0]);
    let near_grazing = var([0.5, 0.0, 0.5], [0.0, 3.0, -1.0]);
    assert!((near_steep - 0.0025).abs() < 1e-12, "0.5 m x 0.1 rad, straight down: {near_steep}");
    assert!(far_steep > 8.0 * near_steep);
    assert!(near_grazing > 10.0 * near_steep);
}

#[test]
fn undershoot_compensation_turns_a_head_ray_back_onto_its_target() {
    // Eye above the near edge, the robot's face across the table, a target on it. A head that makes 69 % of the
    // gaze shift from the robot toward the target (in yaw and pitch) points beyond the target; gain 1 / 0.69 undoes it.
    let (eye, robot, target) = ([1.0, -0.25, 0.85], [1.0, 1.25, 0.40], [1.3, 0.45, 0.0]);
    let angles = |d: [f64; 3]| ((-d[0]).atan2(d[1]), d[2].atan2(d[0].hypot(d[1])));
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let (rest, aim) = (angles(sub(robot, eye)), angles(sub(target, eye)));
    let head = (rest.0 + 0.69 * (aim.0 - rest.0), rest.1 + 0.69 * (aim.1 - rest.1));
    let direction = [-head.0.sin() * head.1.cos(), head.0.cos() * head.1.cos(), head.1.sin()];
    let ray = Ray::new(eye, direction).unwrap();
    let raw = ray.hit_table().unwrap();
    assert!(raw.y_m > target[1] + 0.2, "the undershooting head looks beyond the target: {raw:?}");
    let fixed = compensate_undershoot(&ray, robot, 1.0 / 0.69).hit_table().unwrap();
    assert!((fixed.x_m - target[0]).abs() < 1e-9 && (fixed.y_m - target[1]).abs() < 1e-9, "{fixed:?}");
    assert_eq!(compensate_undershoot(&ray, robot, 1.0), ray, "gain 1 is off");
}
