//! Temporary probe: per-joint angle rms, foot heights.
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let scene = kdcap_scene::Scene::load(std::path::Path::new(&args[1])).unwrap();
    let mut opts = kdcap_scene::RunOptions::default();
    if let Some(c) = args.get(2) { if !c.is_empty() { opts.clips.push(c.into()); } }
    if let Some(s) = args.get(3) { if !s.is_empty() {opts.set = Some(s.clone()); }}
    let secs: f64 = args.get(4).map_or(5.0, |s| s.parse().unwrap());
    let mut w = kdcap_scene::World::from_scene(&scene, &opts).unwrap();
    let spec = w.characters[0].character.spec().clone();
    let steps = (secs / w.dt_s()) as usize;
    for k in 0..steps {
        w.step();
        if k % 480 == 0 {
            let c = &w.characters[0];
            println!("t={:.2} lowest={:.3} toeL tgt y={:.3} act y={:.3} footL tgt {:.3} act {:.3}", w.time_s(), c.character.lowest_point_y_m(&w.physics), c.targets().com_m[13].y, c.state().segments[13].com_m.y, c.targets().com_m[12].y, c.state().segments[12].com_m.y);
        }
    }
    let c = &w.characters[0];
    for (j, s) in spec.segments.iter().enumerate().skip(1) {
        println!("{:16} joint rms {:.3} max {:.3} | body rms {:.3}", s.kind.name(), c.metrics.joint(j-1).unwrap().rms(), c.metrics.joint(j-1).unwrap().max(), c.metrics.body(j).unwrap().rms());
    }
}
