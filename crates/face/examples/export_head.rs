//! Writes the generated head (a preset, at a resolution) as OBJ files plus its landmarks:
//! `cargo run -p face --example export_head -- OUT_DIR [PRESET] [RESOLUTION]`.
//! `head.obj` has per-vertex colours (sRGB) after each `v` (a common OBJ extension); the eyeballs
//! and the mouth interior get one OBJ each. A fourth argument
//! `jaw`, `tissue` or `regions` colours the skin by jaw weight, soft-tissue depth or region.

use std::io::Write;
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let out = PathBuf::from(args.next().unwrap_or_else(|| ".".into()));
    let preset = args.next().unwrap_or_else(|| "average".into());
    let resolution: usize = args.next().map(|s| s.parse()).transpose()?.unwrap_or(20_000);
    let params = face::HeadParams::preset(&preset).ok_or(format!("no preset `{preset}`"))?;
    let head = face::generate_head(&params, resolution)?;
    let colors: Vec<[f32; 3]> = match args.next().as_deref() {
        Some("jaw") => head.jaw_weights.iter().map(|&w| [w, 0.2, 1.0 - w]).collect(),
        Some("tissue") => head
            .tissue_depth_cm
            .iter()
            .map(|&d| {
                let t = (d / 2.0).clamp(0.0, 1.0);
                [t, 1.0 - t, 0.3]
            })
            .collect(),
        Some("regions") => head
            .regions
            .iter()
            .map(|&r| {
                let k = r as usize as f32;
                [(k * 0.37).fract(), (k * 0.61 + 0.3).fract(), (k * 0.83 + 0.6).fract()]
            })
            .collect(),
        // OBJ viewers show vertex colours as they are: display (sRGB) values.
        _ => head.colors.iter().map(|&c| face::color::linear_to_srgb(c)).collect(),
    };
    std::fs::create_dir_all(&out)?;

    let mut obj = std::io::BufWriter::new(std::fs::File::create(out.join("head.obj"))?);
    for (p, c) in head.mesh.positions.iter().zip(&colors) {
        writeln!(obj, "v {} {} {} {} {} {}", p.x, p.y, p.z, c[0], c[1], c[2])?;
    }
    for t in &head.mesh.triangles {
        writeln!(obj, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1)?;
    }
    // The eyeballs (eye0, eye1) and the mouth interior (cavity_upper.obj, teeth_upper.obj, ...),
    // at rest, each in its own file.
    let mut parts: Vec<(String, &face::Mesh, &[[f32; 3]])> = head
        .eyes
        .iter()
        .enumerate()
        .map(|(k, e)| (format!("eye{k}"), &e.mesh, &e.colors[..]))
        .collect();
    parts.extend(
        head.mouth
            .parts
            .iter()
            .map(|p| (p.name.to_string(), &p.mesh, &p.colors[..])),
    );
    for (name, mesh, colors) in parts {
        let mut file = std::io::BufWriter::new(std::fs::File::create(out.join(format!("{name}.obj")))?);
        for (p, c) in mesh.positions.iter().zip(colors) {
            let c = face::color::linear_to_srgb(*c);
            writeln!(file, "v {} {} {} {} {} {}", p.x, p.y, p.z, c[0], c[1], c[2])?;
        }
        for t in &mesh.triangles {
            writeln!(file, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1)?;
        }
    }
    let ids: Vec<String> = head.landmarks.0.iter().map(u32::to_string).collect();
    std::fs::write(
        out.join("landmarks.json"),
        format!("{{\"landmarks68\": [{}]}}\n", ids.join(", ")),
    )?;
    println!(
        "{} skin vertices, {} triangles, {} boundary loops -> {}",
        head.mesh.vertex_count(),
        head.mesh.triangle_count(),
        head.mesh.boundary_loops().len(),
        out.display()
    );
    Ok(())
}
