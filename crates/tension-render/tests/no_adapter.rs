//! Where no adapter exists at all, `Renderer::new` is a typed error that says what to install.
//! Simulated by asking wgpu for a backend this platform does not have; alone in its own test
//! binary because it sets an environment variable.

use tension_render::{RenderConfig, RenderError, Renderer};

#[test]
#[cfg(not(target_vendor = "apple"))]
fn no_adapter_is_a_clear_typed_error() {
    // SAFETY: the only test in this binary, so no other thread reads the environment.
    unsafe { std::env::set_var("WGPU_BACKEND", "metal") };
    match Renderer::new(RenderConfig::default()) {
        Err(e @ RenderError::NoAdapter { .. }) => {
            let msg = e.to_string();
            assert!(
                msg.contains("no graphics adapter") && msg.contains("mesa-vulkan-drivers"),
                "{msg}"
            );
        }
        Err(e) => panic!("expected NoAdapter, got {e}"),
        Ok(r) => panic!("expected NoAdapter, got {}", r.adapter_summary()),
    }
}
