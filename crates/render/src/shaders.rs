//! WGSL sources. Each program is `common.wgsl` followed by its own file (the skinned program
//! also includes `mesh.wgsl`, whose shading it shares).

const COMMON: &str = include_str!("shaders/common.wgsl");

/// A shader program's name and full source.
pub(crate) struct ShaderSource {
    pub name: &'static str,
    pub source: String,
}

fn program(name: &'static str, body: &str) -> ShaderSource {
    ShaderSource {
        name,
        source: format!("{COMMON}\n{body}"),
    }
}

/// Lit instanced meshes.
pub(crate) fn mesh() -> ShaderSource {
    program("mesh.wgsl", include_str!("shaders/mesh.wgsl"))
}

/// Skinned meshes: the lit mesh program plus skinned vertex entry points (lit and shadow).
pub(crate) fn skinned() -> ShaderSource {
    ShaderSource {
        name: "skinned.wgsl",
        source: format!(
            "{COMMON}\n{}\n{}",
            include_str!("shaders/mesh.wgsl"),
            include_str!("shaders/skinned.wgsl")
        ),
    }
}

/// Shadow-map depth pass.
pub(crate) fn shadow() -> ShaderSource {
    program("shadow.wgsl", include_str!("shaders/shadow.wgsl"))
}

/// Lines, points and overlay triangles.
pub(crate) fn overlay() -> ShaderSource {
    program("overlay.wgsl", include_str!("shaders/overlay.wgsl"))
}

/// Every program the renderer compiles.
#[cfg(test)]
pub(crate) fn all() -> [ShaderSource; 4] {
    [mesh(), shadow(), overlay(), skinned()]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Parses and validates `source` with naga, as wgpu does before compiling it.
    fn validate(name: &str, source: &str) -> Result<(), String> {
        let module = naga::front::wgsl::parse_str(source)
            .map_err(|e| format!("{name}: {}", e.emit_to_string(source)))?;
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&module)
        .map_err(|e| format!("{name}: {}", e.emit_to_string(source)))?;
        Ok(())
    }

    #[test]
    fn every_shader_parses_and_validates_with_naga() {
        let files: Vec<_> = std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/src/shaders"))
            .unwrap()
            .map(|entry| entry.unwrap().file_name().into_string().unwrap())
            .filter(|name| {
                std::path::Path::new(name)
                    .extension()
                    .is_some_and(|e| e == "wgsl")
                    && name != "common.wgsl"
            })
            .collect();
        let programs = all();
        // Every .wgsl file on disk is a compiled program (nothing unvalidated lies around).
        for file in &files {
            assert!(
                programs.iter().any(|p| p.name == file),
                "{file} is not compiled by the renderer"
            );
        }
        assert_eq!(files.len(), programs.len());
        for program in programs {
            validate(program.name, &program.source).unwrap_or_else(|e| panic!("{e}"));
        }
    }

    #[test]
    fn naga_rejects_a_broken_shader() {
        // Guards the test above against passing vacuously: a fragment returning vec3 where its
        // signature says vec4 must fail validation.
        let mesh = mesh().source;
        let broken = mesh.replace(
            "return encode_output(vec4<f32>(rgb, alpha));",
            "return vec3<f32>(rgb);",
        );
        assert_ne!(broken, mesh);
        assert!(validate("broken", &broken).is_err());
    }
}
