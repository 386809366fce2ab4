use face::rig::{Face, MuscleLayout, RigConfig, RigInput};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let dir = std::path::PathBuf::from("/work/shared/faces/ict-facekit");
    let mesh = face::load_obj(&dir.join("ict_skin_face_headneck.obj")).unwrap();
    let lm = face::load_landmarks_json(&dir.join("landmarks.json"), mesh.positions.len()).unwrap();
    let layout = MuscleLayout::default_layout().unwrap();
    let mut cfg = RigConfig::default();
    for kv in &args[2..] { let (k,v)=kv.split_once('=').unwrap(); cfg.set(k, v.parse().unwrap()).unwrap(); }
    let solver = tension_core::SolverConfig { max_sweeps: 250, ..Face::default_solver_config() };
    let mut f = Face::new(RigInput::new(&mesh, &lm), &layout, &cfg, solver).unwrap();
    f.set_increments(1);
    let set = facs::AuSet::parse(&args[1]).unwrap();
    let (m, r) = f.status_for(&set);
    for k in 0..6 {
        let rep = f.apply_status(&m, &r, |_, _| {}).unwrap();
        let r0 = rep[0].report;
        println!("{k} sweeps {} residual {:.3e} move {:.3e} conv {}", r0.sweeps, r0.residual, r0.largest_move_cm, r0.converged);
        if r0.converged { break; }
        if k == 5 { worst(&f); }
        if let Ok(ids) = std::env::var("SHOW") { show(&f, &ids.split(",").map(|v| v.parse().unwrap()).collect::<Vec<_>>()); }
    }
}
#[allow(dead_code)]
pub fn worst(f: &Face) {
    let s = f.solver();
    let net = s.net();
    let x = s.positions();
    let mut v: Vec<(f32, usize)> = Vec::new();
    for i in 0..net.point_count() {
        if !net.kinds()[i].is_free() { continue; }
        let (force, k, _) = tension_core::solver::cpu::gather(net, x, glam::Vec3::ZERO, i);
        if k > 0.0 { v.push(((force / k).length(), i)); }
    }
    v.sort_by(|a, b| b.0.total_cmp(&a.0));
    for &(r, i) in v.iter().take(8) {
        println!("point {i} kind {:?} dl {r:.4} at {:?} deg {}", net.kinds()[i], x[i], net.degree()[i]);
    }
}
#[allow(dead_code)]
pub fn show(f: &Face, ids: &[usize]) {
    let s = f.solver();
    let net = s.net();
    let x = s.positions();
    for &i in ids {
        println!("v{i} rest {:?} now {:?} floor {:?}", net.rest_positions()[i], x[i], s.floors()[i]);
        for (j, rest, law) in net.row(i) {
            let l = (glam::Vec3::from_slice(&x[j as usize]) - glam::Vec3::from_slice(&x[i])).length();
            println!("   -> {j} {:?} rest {rest:.3} len {l:.3} law {law} k {:.3} lim {:.2}", net.kinds()[j as usize], net.laws()[law as usize].stiffness, net.laws()[law as usize].limit_stretch);
        }
    }
}
