//! Integration tests of kdcap-render on a real wgpu device (Mesa lavapipe where there is no
//! GPU): golden images of the canonical draw lists, pixel-level behaviour checks and glTF
//! loading. Without an adapter the GPU tests skip with a reason, unless `CI` is set.

mod support;

mod behaviour;
mod gltf_loading;
mod golden;
mod skinned;
