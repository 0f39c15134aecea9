//! Temporary probe: runs a scene headless and prints the report.
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let scene = kdcap_scene::Scene::load(std::path::Path::new(&args[1])).unwrap();
    let mut opts = kdcap_scene::RunOptions::default();
    if let Some(c) = args.get(2) { if !c.is_empty() { opts.clips.push(c.into()); } }
    if let Some(s) = args.get(3) { opts.seconds = Some(s.parse().unwrap()); }
    if let Some(s) = args.get(4) { opts.set = Some(s.clone()); }
    if let Some(s) = args.get(5) { opts.damping = Some(s.parse().unwrap()); }
    let r = kdcap_scene::run_headless(&scene, &opts).unwrap();
    println!("{}", r.to_json());
}
