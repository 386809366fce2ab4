//! Every WGSL shader of the crate parses and validates with naga, on any machine (no GPU), and
//! they all declare the same `Frame` uniform block with the layout the Rust side writes.

use tension_render::SHADERS;

/// Bytes of `Frame` as the Rust side lays it out: a mat4 and five vec4s.
const FRAME_BYTES: u32 = 64 + 5 * 16;

fn parse(name: &str, src: &str) -> naga::Module {
    naga::front::wgsl::parse_str(src).unwrap_or_else(|e| panic!("{name} does not parse:\n{}", e.emit_to_string(src)))
}

#[test]
fn every_shader_parses_and_validates() {
    assert!(!SHADERS.is_empty());
    for (name, src) in SHADERS {
        let module = parse(name, src);
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::default(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{name} does not validate: {e:?}"));
        for (entry, stage) in [
            ("vs_main", naga::ShaderStage::Vertex),
            ("fs_main", naga::ShaderStage::Fragment),
        ] {
            assert!(
                module.entry_points.iter().any(|e| e.name == entry && e.stage == stage),
                "{name} lacks {entry}"
            );
        }
    }
}

#[test]
fn every_shader_declares_the_same_frame_uniforms() {
    let mut first: Option<(String, Vec<(String, u32)>)> = None;
    for (name, src) in SHADERS {
        let module = parse(name, src);
        let (handle, ty) = module
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some("Frame"))
            .unwrap_or_else(|| panic!("{name} has no Frame struct"));
        let naga::TypeInner::Struct { members, span } = &ty.inner else {
            panic!("{name}: Frame is not a struct");
        };
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(module.to_ctx()).unwrap();
        assert_eq!(layouter[handle].size, FRAME_BYTES, "{name}: Frame size");
        assert_eq!(*span, FRAME_BYTES, "{name}: Frame span");
        let fields: Vec<(String, u32)> = members
            .iter()
            .map(|m| (m.name.clone().unwrap_or_default(), m.offset))
            .collect();
        match &first {
            None => first = Some((name.to_string(), fields)),
            Some((first_name, f)) => assert_eq!(f, &fields, "{name} differs from {first_name}"),
        }
    }
}
