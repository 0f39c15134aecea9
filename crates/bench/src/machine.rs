//! What the benchmark ran on.

use serde::Serialize;

/// The machine's CPU.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Machine {
    /// The CPU model (`/proc/cpuinfo`'s `model name`; `unknown` elsewhere).
    pub cpu_model: String,
    /// Logical cores available to this process.
    pub cores: usize,
}

impl Machine {
    /// Reads this machine's CPU model and core count.
    pub fn detect() -> Self {
        let cpu_model = std::fs::read_to_string("/proc/cpuinfo")
            .ok()
            .and_then(|text| {
                text.lines()
                    .find(|l| l.starts_with("model name"))
                    .and_then(|l| l.split_once(':'))
                    .map(|(_, v)| v.trim().to_owned())
            })
            .unwrap_or_else(|| "unknown".to_owned());
        let cores = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
        Self { cpu_model, cores }
    }
}
