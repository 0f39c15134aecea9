//! The GUI: the operator panel, the 3D views and the actor projection.

pub mod actor;
pub mod actor_hud;
pub mod app;
pub mod body_map;
pub mod controls;
pub mod display;
pub mod gain_file;
pub mod gains_section;
pub mod gui_args;
pub mod objects_panel;
pub mod panel;
pub mod plots;
pub mod scene_view;
pub mod screenshot;
pub mod shortcuts;
pub mod status;
pub mod toolbar;
pub mod viewport3d;
