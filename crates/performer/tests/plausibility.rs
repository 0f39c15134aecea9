//! Every shipped script performs plausibly: constant bones, hinges bending one way, joints in
//! range, planted feet still, feet on the floor, no jumps, bounded angular speed.

mod common;

use kdcap_performer::Performance;

#[test]
fn every_script_keeps_the_plausibility_bounds() {
    let scripts = common::scripts();
    assert!(
        scripts.len() >= 7,
        "expected the default and six scene scripts, found {scripts:?}"
    );
    let mut failures = Vec::new();
    for path in scripts {
        let performance = Performance::from_file(&path, 1.75).unwrap();
        let report = common::measure_performance(&performance, 120.0);
        println!("{}: {report:?}", path.display());
        for v in report.violations() {
            failures.push(format!("{}: {v}", path.display()));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
