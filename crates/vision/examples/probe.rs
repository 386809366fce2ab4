//! Runs the tracker over PNG frames and prints what it finds (a development probe).
//!
//! `cargo run --release -p vision --example probe -- FRAME.png...`

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut tracker = vision::Tracker::new(vision::FaceModels::load()?);
    for path in std::env::args().skip(1) {
        let img = image::open(&path)?.to_rgb8();
        let (w, h) = img.dimensions();
        let t = std::time::Instant::now();
        let face = tracker.track(img.as_raw(), w, h)?;
        let ms = t.elapsed().as_secs_f64() * 1e3;
        match face {
            None => println!("{path}: no face ({ms:.1} ms)"),
            Some(f) => {
                println!(
                    "{path}: presence {:.3} detected {} crop {:?} ({ms:.1} ms)",
                    f.presence, f.detected, f.crop
                );
                let s: Vec<String> = f.points.iter().map(|p| format!("{:.2},{:.2}", p[0], p[1])).collect();
                println!("POINTS {}", s.join(" "));
                if let Some(n) = vision::Neutral::new(&f.points) {
                    let r: Vec<String> = n
                        .regions()
                        .iter()
                        .map(|g| {
                            vision::FaceRegion::ALL
                                .iter()
                                .position(|x| x == g)
                                .unwrap_or(0)
                                .to_string()
                        })
                        .collect();
                    println!("REGIONS {}", r.join(" "));
                }
            }
        }
    }
    Ok(())
}
