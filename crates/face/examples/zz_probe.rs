fn main() {
    let head = face::generate_head(&face::HeadParams::default(), 7000).unwrap();
    let p = &head.mesh.positions;
    let lm = head.landmarks.positions(p).unwrap();
    for i in [0usize, 8, 16, 33, 48, 51, 54, 57, 60, 62, 64, 66] {
        println!("lm{i}: {:?}", lm[i]);
    }
    println!("hinge {:?} {:?}", head.jaw_hinge.right, head.jaw_hinge.left);
    // skin z profile on the midline near the mouth, and at x=2.5
    for x in [0.0f32, 1.5, 2.5, 3.5] {
        for k in 0..14 {
            let y = lm[62].y + 2.0 - 0.5 * k as f32;
            let best = p.iter().zip(&head.mesh.normals).filter(|(q, n)| n.z > 0.2 && (q.x - x).abs() < 0.4 && (q.y - y).abs() < 0.3).map(|(q, _)| q.z).fold(f32::MIN, f32::max);
            print!("({y:.1}:{best:.2}) ");
        }
        println!(" x={x}");
    }
    println!("eyes {:?} r {}", head.eyes[0].centre, head.eyes[0].radius);
}
