//! Temporary probe: per-segment errors over time.
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let scene = kdcap_scene::Scene::load(std::path::Path::new(&args[1])).unwrap();
    let mut opts = kdcap_scene::RunOptions::default();
    if let Some(c) = args.get(2) { if !c.is_empty() { opts.clips.push(c.into()); } }
    if let Some(s) = args.get(3) { if !s.is_empty() {opts.set = Some(s.clone()); }}
    let mut w = kdcap_scene::World::from_scene(&scene, &opts).unwrap();
    let names: Vec<String> = w.characters[0].character.spec().segments.iter().map(|s| s.kind.name().to_string()).collect();
    println!("{}", names.join(" "));
    for k in 0..2400 {
        w.step();
        if k % 240 == 0 || k < 3 {
            let c = &w.characters[0];
            let e: Vec<String> = c.metrics.last_body_errors().iter().map(|e| format!("{:.3}", e)).collect();
            let pel = c.state().segments[0].com_m; let tp = c.targets().com_m[0];
            println!("t={:.3} pel {:.3?} tgt {:.3?} | {}", w.time_s(), pel, tp, e.join(" "));
        }
    }
}
