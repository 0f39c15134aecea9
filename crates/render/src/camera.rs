//! Perspective cameras and the controllers that place them: orbit, follow, first person, fixed.

use glam::{Mat4, Quat, Vec3};

/// A perspective camera. The aspect ratio is not stored: it follows the target size at render
/// time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye position in the world, m.
    pub eye: Vec3,
    /// Point looked at, m.
    pub target: Vec3,
    /// Up direction (world +Y unless rolled).
    pub up: Vec3,
    /// Vertical field of view, radians.
    pub fov_y_rad: f32,
    /// Near clip distance, m.
    pub near_m: f32,
    /// Far clip distance, m.
    pub far_m: f32,
}

impl Camera {
    /// Default vertical field of view: 50°.
    pub const DEFAULT_FOV_Y_RAD: f32 = 50.0 * std::f32::consts::PI / 180.0;

    /// A fixed camera at `eye` looking at `target`, world +Y up.
    pub fn look_at(eye: Vec3, target: Vec3) -> Self {
        Self {
            eye,
            target,
            up: Vec3::Y,
            fov_y_rad: Self::DEFAULT_FOV_Y_RAD,
            near_m: 0.05,
            far_m: 200.0,
        }
    }

    /// The same camera with a vertical field of view of `fov_y_rad`.
    #[must_use]
    pub fn with_fov_y_rad(self, fov_y_rad: f32) -> Self {
        Self { fov_y_rad, ..self }
    }

    /// Camera-from-world (view) matrix.
    pub fn view_from_world(&self) -> Mat4 {
        // A degenerate camera (eye on target, or looking along `up`) falls back to a valid one
        // instead of producing NaN.
        let forward = (self.target - self.eye)
            .try_normalize()
            .unwrap_or(Vec3::NEG_Z);
        let up = if forward.cross(self.up).length_squared() > 1e-12 {
            self.up
        } else if forward.cross(Vec3::Z).length_squared() > 1e-12 {
            Vec3::Z
        } else {
            Vec3::X
        };
        glam::camera::rh::view::look_to_mat4(self.eye, forward, up)
    }

    /// Clip-from-camera (projection) matrix for a target of `width` × `height` pixels, depth
    /// 0..1.
    pub fn clip_from_view(&self, width: u32, height: u32) -> Mat4 {
        let aspect = width.max(1) as f32 / height.max(1) as f32;
        let near = self.near_m.max(1e-4);
        let far = self.far_m.max(near * 2.0);
        glam::camera::rh::proj::directx::perspective(
            self.fov_y_rad.clamp(0.01, 3.1),
            aspect,
            near,
            far,
        )
    }

    /// Clip-from-world matrix for a target of `width` × `height` pixels.
    pub fn clip_from_world(&self, width: u32, height: u32) -> Mat4 {
        self.clip_from_view(width, height) * self.view_from_world()
    }

    /// Where `p_in_world` lands in a `width` × `height` image, in pixels from the top-left
    /// corner (x right, y down); `None` when it is behind the camera. The result may lie
    /// outside the image. Useful to check a screenshot shows something where expected.
    pub fn world_to_pixel(&self, p_in_world: Vec3, width: u32, height: u32) -> Option<glam::Vec2> {
        let clip = self.clip_from_world(width, height) * p_in_world.extend(1.0);
        if clip.w <= 0.0 {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        Some(glam::Vec2::new(
            (ndc.x + 1.0) * 0.5 * width as f32,
            (1.0 - ndc.y) * 0.5 * height as f32,
        ))
    }
}

/// A camera circling a target point, driven by mouse drags and the scroll wheel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    /// Point orbited, m.
    pub target: Vec3,
    /// Angle about world +Y, radians; 0 looks along -Z (the eye is on +Z).
    pub yaw_rad: f32,
    /// Elevation above the horizon, radians, kept inside ±85°.
    pub pitch_rad: f32,
    /// Eye-to-target distance, m.
    pub distance_m: f32,
    /// Vertical field of view, radians.
    pub fov_y_rad: f32,
    /// Radians turned per pixel dragged.
    pub radians_per_px: f32,
}

impl Default for OrbitCamera {
    fn default() -> Self {
        Self {
            target: Vec3::new(0.0, 0.9, 0.0),
            yaw_rad: 0.5,
            pitch_rad: 0.25,
            distance_m: 4.0,
            fov_y_rad: Camera::DEFAULT_FOV_Y_RAD,
            radians_per_px: 0.008,
        }
    }
}

impl OrbitCamera {
    const MAX_PITCH_RAD: f32 = 85.0 * std::f32::consts::PI / 180.0;

    /// Turns the camera by a mouse drag of (`dx_px`, `dy_px`): right drags orbit right, down
    /// drags look from higher up.
    pub fn drag(&mut self, dx_px: f32, dy_px: f32) {
        self.yaw_rad -= dx_px * self.radians_per_px;
        self.pitch_rad = (self.pitch_rad + dy_px * self.radians_per_px)
            .clamp(-Self::MAX_PITCH_RAD, Self::MAX_PITCH_RAD);
    }

    /// Moves the target in the view plane by a drag of (`dx_px`, `dy_px`) on a target
    /// `height_px` tall, so the point under the cursor stays under it.
    pub fn pan(&mut self, dx_px: f32, dy_px: f32, height_px: f32) {
        let camera = self.camera();
        let forward = (camera.target - camera.eye).normalize_or_zero();
        let right = forward.cross(Vec3::Y).normalize_or_zero();
        let up = right.cross(forward);
        let metres_per_px =
            2.0 * self.distance_m * (self.fov_y_rad * 0.5).tan() / height_px.max(1.0);
        self.target += (-right * dx_px + up * dy_px) * metres_per_px;
    }

    /// Zooms by scroll `steps` (positive = closer), 10 % per step, keeping 0.1..1000 m.
    pub fn zoom(&mut self, steps: f32) {
        self.distance_m = (self.distance_m * 0.9_f32.powf(steps)).clamp(0.1, 1000.0);
    }

    /// The camera for the current angles.
    pub fn camera(&self) -> Camera {
        let rotation = Quat::from_rotation_y(self.yaw_rad) * Quat::from_rotation_x(-self.pitch_rad);
        let eye = self.target + rotation * Vec3::new(0.0, 0.0, self.distance_m);
        Camera::look_at(eye, self.target).with_fov_y_rad(self.fov_y_rad)
    }
}

/// A camera that trails a moving transform, with exponential damping.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FollowCamera {
    /// Eye position relative to the followed point, in the world frame, m.
    pub offset_m: Vec3,
    /// Point looked at relative to the followed point, m.
    pub look_offset_m: Vec3,
    /// Time for the camera to close 63 % of the gap to where it should be, s (0 = rigid).
    pub time_constant_s: f32,
    /// Vertical field of view, radians.
    pub fov_y_rad: f32,
    /// The smoothed followed point, m; `None` until the first update.
    pub smoothed: Option<Vec3>,
}

impl Default for FollowCamera {
    fn default() -> Self {
        Self {
            offset_m: Vec3::new(1.5, 0.8, 3.5),
            look_offset_m: Vec3::new(0.0, 0.1, 0.0),
            time_constant_s: 0.3,
            fov_y_rad: Camera::DEFAULT_FOV_Y_RAD,
            smoothed: None,
        }
    }
}

impl FollowCamera {
    /// Moves the smoothed point towards the translation of `world_from_followed` over `dt_s`.
    /// The first update jumps straight there.
    pub fn update(&mut self, world_from_followed: Mat4, dt_s: f32) {
        let goal = world_from_followed.w_axis.truncate();
        let next = match self.smoothed {
            Some(current) if self.time_constant_s > 0.0 && dt_s.is_finite() => {
                let keep = (-dt_s.max(0.0) / self.time_constant_s).exp();
                goal + (current - goal) * keep
            }
            _ => goal,
        };
        if next.is_finite() {
            self.smoothed = Some(next);
        }
    }

    /// The camera for the smoothed point (the origin before the first update).
    pub fn camera(&self) -> Camera {
        let followed = self.smoothed.unwrap_or(Vec3::ZERO);
        Camera::look_at(followed + self.offset_m, followed + self.look_offset_m)
            .with_fov_y_rad(self.fov_y_rad)
    }
}

/// The view from a head transform (the actor's HMD-like view).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FirstPersonCamera {
    /// Eye position in the head's frame, m.
    pub eye_in_head: Vec3,
    /// Viewing direction in the head's frame.
    pub forward_in_head: Vec3,
    /// Up direction in the head's frame.
    pub up_in_head: Vec3,
    /// Vertical field of view, radians.
    pub fov_y_rad: f32,
}

impl Default for FirstPersonCamera {
    fn default() -> Self {
        Self {
            eye_in_head: Vec3::new(0.0, 0.08, 0.1),
            forward_in_head: Vec3::Z,
            up_in_head: Vec3::Y,
            fov_y_rad: 90.0_f32.to_radians(),
        }
    }
}

impl FirstPersonCamera {
    /// The camera at the eyes of a head at `world_from_head`.
    pub fn camera(&self, world_from_head: Mat4) -> Camera {
        let eye = world_from_head.transform_point3(self.eye_in_head);
        let forward = world_from_head.transform_vector3(self.forward_in_head);
        let up = world_from_head.transform_vector3(self.up_in_head);
        Camera {
            up,
            near_m: 0.02,
            ..Camera::look_at(eye, eye + forward).with_fov_y_rad(self.fov_y_rad)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn project(camera: &Camera, p: Vec3) -> Vec3 {
        camera.clip_from_world(200, 100).project_point3(p)
    }

    #[test]
    fn fixed_camera_puts_its_target_at_the_centre() {
        let camera = Camera::look_at(Vec3::new(3.0, 2.0, 5.0), Vec3::new(0.0, 1.0, 0.0));
        let ndc = project(&camera, Vec3::new(0.0, 1.0, 0.0));
        assert!(ndc.x.abs() < 1e-5 && ndc.y.abs() < 1e-5, "{ndc}");
        assert!((0.0..1.0).contains(&ndc.z));
    }

    #[test]
    fn world_to_pixel_maps_the_target_to_the_image_centre() {
        let camera = Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO);
        let centre = camera.world_to_pixel(Vec3::ZERO, 200, 100).unwrap();
        assert!(
            (centre - glam::Vec2::new(100.0, 50.0)).length() < 1e-3,
            "{centre}"
        );
        let above = camera.world_to_pixel(Vec3::Y, 200, 100).unwrap();
        assert!(above.y < 50.0, "up is towards row 0: {above}");
        assert_eq!(
            camera.world_to_pixel(Vec3::new(0.0, 0.0, 6.0), 200, 100),
            None
        );
    }

    #[test]
    fn aspect_follows_the_target_size() {
        let camera = Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO);
        let p = Vec3::new(1.0, 1.0, 0.0);
        let wide = camera.clip_from_world(200, 100).project_point3(p);
        let square = camera.clip_from_world(100, 100).project_point3(p);
        assert!((wide.y - square.y).abs() < 1e-6);
        assert!((wide.x * 2.0 - square.x).abs() < 1e-5);
    }

    #[test]
    fn degenerate_camera_stays_finite() {
        let straight_down = Camera::look_at(Vec3::new(0.0, 5.0, 0.0), Vec3::ZERO);
        let same_point = Camera::look_at(Vec3::ONE, Vec3::ONE);
        for camera in [straight_down, same_point] {
            assert!(camera.clip_from_world(64, 64).is_finite());
        }
    }

    #[test]
    fn orbit_drag_turns_and_clamps_pitch() {
        let mut orbit = OrbitCamera {
            yaw_rad: 0.0,
            pitch_rad: 0.0,
            ..OrbitCamera::default()
        };
        let eye = orbit.camera().eye - orbit.target;
        assert!((eye - Vec3::new(0.0, 0.0, 4.0)).length() < 1e-5, "{eye}");
        orbit.drag(100.0, 0.0);
        let eye = orbit.camera().eye - orbit.target;
        assert!(eye.x < -1.0, "dragging right moves the eye to -X: {eye}");
        assert!((eye.length() - 4.0).abs() < 1e-4);
        orbit.drag(0.0, 1e6);
        assert!(orbit.pitch_rad < 1.49 && orbit.camera().eye.y > orbit.target.y + 3.9);
        orbit.zoom(1.0);
        assert!((orbit.distance_m - 3.6).abs() < 1e-5);
    }

    #[test]
    fn orbit_pan_moves_the_target_sideways() {
        let mut orbit = OrbitCamera {
            yaw_rad: 0.0,
            pitch_rad: 0.0,
            ..OrbitCamera::default()
        };
        let before = orbit.target;
        orbit.pan(10.0, 0.0, 100.0);
        let moved = orbit.target - before;
        assert!(
            moved.x < 0.0 && moved.y.abs() < 1e-6 && moved.z.abs() < 1e-6,
            "{moved}"
        );
    }

    #[test]
    fn follow_camera_damps_exponentially() {
        let mut follow = FollowCamera {
            time_constant_s: 1.0,
            ..FollowCamera::default()
        };
        follow.update(Mat4::IDENTITY, 0.016);
        assert_eq!(follow.smoothed, Some(Vec3::ZERO));
        follow.update(Mat4::from_translation(Vec3::new(10.0, 0.0, 0.0)), 1.0);
        let x = follow.smoothed.unwrap().x;
        assert!((x - 10.0 * (1.0 - (-1.0_f32).exp())).abs() < 1e-4, "{x}");
        follow.update(Mat4::from_translation(Vec3::new(10.0, 0.0, 0.0)), f32::NAN);
        assert_eq!(follow.smoothed.unwrap().x, 10.0);
        let camera = follow.camera();
        assert_eq!(camera.eye, Vec3::new(10.0, 0.0, 0.0) + follow.offset_m);
    }

    #[test]
    fn first_person_looks_along_the_heads_forward() {
        let head = Mat4::from_rotation_translation(
            Quat::from_rotation_y(std::f32::consts::FRAC_PI_2),
            Vec3::new(0.0, 1.7, 0.0),
        );
        let camera = FirstPersonCamera::default().camera(head);
        let forward = (camera.target - camera.eye).normalize();
        assert!((forward - Vec3::X).length() < 1e-5, "{forward}");
        assert!(camera.eye.y > 1.7);
    }
}
