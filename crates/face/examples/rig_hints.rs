//! Prints the rig's estimated hints of an imported head, one vertex per line (`jaw_weight
//! tissue_depth_cm`), for inspecting how a head will be rigged:
//! `cargo run -p face --example rig_hints -- MESH LANDMARKS.json > hints.txt`.

use std::io::Write;
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let mesh = PathBuf::from(args.next().ok_or("usage: rig_hints MESH LANDMARKS.json")?);
    let lm = args.next().map(PathBuf::from);
    let head = face::load_head(&mesh, lm.as_deref())?;
    let landmarks = head.landmarks.ok_or("the head has no landmarks")?;
    let lm = landmarks
        .positions(&head.mesh.positions)
        .ok_or("landmark out of range")?;
    let hinge = face::rig::estimate::estimate_jaw_hinge(&lm);
    let jaw = face::rig::estimate::estimate_jaw_weights_on_mesh(&head.mesh, &lm, &hinge);
    let depth = face::rig::estimate::estimate_tissue_depth(&head.mesh.positions, &lm);
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    for (w, d) in jaw.iter().zip(&depth) {
        writeln!(out, "{w} {d}")?;
    }
    Ok(())
}
