//! The heads the recognition probes read (shared by `examples/eval_renders.rs` and
//! `benches/recognition.rs`): generated presets, and the ICT-FaceKit scan head when
//! `TENSION_FACES_DIR` is set.

use face_render::FaceAssets;

/// A head to read: its name, its rigged face, what it is drawn with.
pub(crate) type Head = (String, face::rig::Face, FaceAssets);

/// The first `presets` generated presets (the average head first) at 7,000 vertices, then the
/// ICT head where `TENSION_FACES_DIR` names the shared faces folder.
pub(crate) fn heads(presets: usize) -> Result<Vec<Head>, Box<dyn std::error::Error>> {
    let mut out = Vec::new();
    for (name, params) in face::HeadParams::presets().into_iter().take(presets) {
        let h = face::generate_head(&params, 7000)?;
        let f = face::rig::rig_generated(&h)?;
        out.push((name.to_string(), f, FaceAssets::from_generated(&h)));
    }
    if let Some(dir) = std::env::var_os("TENSION_FACES_DIR") {
        let dir = std::path::PathBuf::from(dir).join("ict-facekit");
        let imported = face::import::load_head(
            &dir.join("ict_skin_face_headneck.obj"),
            Some(&dir.join("landmarks.json")),
        )?;
        let lm = imported.landmarks.ok_or("the ICT head's landmarks")?;
        out.push((
            "ict".into(),
            face::rig::rig_mesh(&imported.mesh, &lm)?,
            FaceAssets::default(),
        ));
    }
    Ok(out)
}
