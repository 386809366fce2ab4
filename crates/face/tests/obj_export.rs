//! OBJ export keeps vertex order (a round trip is exact) and saving is atomic.

use face::{HeadParams, generate_head, load_obj, parse_obj, save_obj, write_obj};

#[test]
fn obj_round_trip_keeps_vertex_order_and_triangles() {
    let head = generate_head(&HeadParams::default(), 2_000).unwrap();
    let mut text = Vec::new();
    write_obj(&head.mesh, &mut text).unwrap();
    let back = parse_obj(text.as_slice(), std::path::Path::new("memory.obj")).unwrap();
    assert_eq!(back.positions, head.mesh.positions);
    assert_eq!(back.triangles, head.mesh.triangles);
    for (a, b) in back.normals.iter().zip(&head.mesh.normals) {
        assert!(a.distance(*b) < 1e-5);
    }
}

#[test]
fn save_obj_replaces_the_file_and_leaves_no_temporary() {
    let dir = std::env::temp_dir().join(format!("face-save-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("head.obj");
    std::fs::write(&path, "old contents").unwrap();
    let head = generate_head(&HeadParams::default(), 2_000).unwrap();
    save_obj(&head.mesh, &path).unwrap();
    let loaded = load_obj(&path).unwrap();
    assert_eq!(loaded.vertex_count(), head.mesh.vertex_count());
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 1, "only the saved file: {names:?}");
    assert!(save_obj(&head.mesh, &dir.join("missing-dir/head.obj")).is_err());
    std::fs::remove_dir_all(&dir).unwrap();
}
