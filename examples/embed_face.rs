//! Embedding a tension face in your own engine: build the default head, pose it with FACS, step a
//! timeline, and copy positions and normals into your own vertex buffer every frame.
//!
//! Run: `cargo run --release --example embed_face`

use tension::face::rig::{Face, MuscleLayout, RigConfig, RigInput};
use tension::face::{HeadParams, generate_head};

/// Your engine's vertex format.
#[derive(Clone, Copy, Default)]
struct Vertex {
    position: [f32; 3],
    normal: [f32; 3],
}

fn upload(face: &Face, scratch_p: &mut [glam::Vec3], scratch_n: &mut [glam::Vec3], buffer: &mut [Vertex]) {
    face.write_skin_positions(scratch_p);
    face.write_skin_normals(scratch_p, scratch_n);
    for ((v, p), n) in buffer.iter_mut().zip(scratch_p.iter()).zip(scratch_n.iter()) {
        *v = Vertex {
            position: p.to_array(),
            normal: n.to_array(),
        };
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // 1. Load: the generated default head (or `tension::face::load_head(path, Some(landmarks))`
    //    with `RigInput::new(&mesh, &landmarks)` for your own).
    let head = generate_head(&HeadParams::default(), 6000)?;
    let layout = MuscleLayout::default_layout()?;
    let mut face = Face::new(
        RigInput::generated(&head),
        &layout,
        &RigConfig::default(),
        Face::default_solver_config(),
    )?;
    let n = face.vertex_count();
    let (mut p, mut nrm) = (vec![glam::Vec3::ZERO; n], vec![glam::Vec3::ZERO; n]);
    let mut vertex_buffer = vec![Vertex::default(); n];
    println!(
        "rigged {n} skin vertices, {} triangles (index buffer: face.triangles())",
        face.triangles().len()
    );

    // 2. Pose: FACS notation or an emotion name, applied in increments from the current state.
    for aus in ["happiness", "R12B+6", "surprise"] {
        let increments = face.pose(aus)?;
        upload(&face, &mut p, &mut nrm, &mut vertex_buffer);
        let corner = vertex_buffer[face.landmarks().0[48] as usize];
        println!(
            "{aus:>10}: {} increments, {} sweeps in all; right mouth corner at ({:.2}, {:.2}, {:.2}) cm, normal ({:.2}, {:.2}, {:.2})",
            increments.len(),
            increments.iter().map(|i| i.report.sweeps).sum::<u32>(),
            corner.position[0],
            corner.position[1],
            corner.position[2],
            corner.normal[0],
            corner.normal[1],
            corner.normal[2]
        );
        face.relax()?;
    }

    // 3. Play: a timeline, one warm-started solve per frame, your upload in the callback.
    let mut timeline = tension::facs::Timeline::default();
    let smile = tension::facs::AuSet::parse("12D+6B")?;
    timeline.push_au_set(&smile, &tension::facs::IntensityScale::default(), [0.0, 0.3, 0.8, 1.2])?;
    let frames = face.play(&timeline, 24.0, |f, frame| {
        upload(f, &mut p, &mut nrm, &mut vertex_buffer);
        if frame.index % 6 == 0 {
            println!(
                "frame {:>2}: zygomaticus major (left) at {:.2}",
                frame.index,
                frame
                    .muscles
                    .get(tension::facs::Muscle::ZygomaticusMajor, tension::facs::Side::Left)
            );
        }
    })?;
    println!("played {frames} frames at 24 fps");
    Ok(())
}
