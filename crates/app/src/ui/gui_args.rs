//! Command-line options of the GUI, for unattended checks. They are flattened into the commands
//! that open a window (`kdcap` alone, `kdcap run`, `kdcap join`), nowhere else, so that a command
//! without a window refuses them as a usage error instead of ignoring them.

use std::path::PathBuf;

use super::app::Unattended;

/// `--screenshot-after SECONDS --screenshot OUT.png --exit-after SECONDS`.
#[derive(Debug, Clone, Default, PartialEq, clap::Args)]
pub struct GuiArgs {
    /// Take screenshots of both windows this many seconds after the GUI opens.
    #[arg(long, value_name = "SECONDS", value_parser = non_negative_seconds, allow_negative_numbers = true)]
    pub screenshot_after: Option<f64>,
    /// Where the operator window's screenshot goes (PNG); the actor window's goes beside it
    /// as `STEM-actor.png`.
    #[arg(long, value_name = "OUT.png")]
    pub screenshot: Option<PathBuf>,
    /// Close the GUI this many seconds after it opens (after writing pending screenshots).
    #[arg(long, value_name = "SECONDS", value_parser = non_negative_seconds, allow_negative_numbers = true)]
    pub exit_after: Option<f64>,
}

impl GuiArgs {
    /// The flags given, by name (for the error where they can't act, e.g. headless).
    pub fn given(&self) -> Vec<&'static str> {
        let mut given = Vec::new();
        if self.screenshot_after.is_some() {
            given.push("--screenshot-after");
        }
        if self.screenshot.is_some() {
            given.push("--screenshot");
        }
        if self.exit_after.is_some() {
            given.push("--exit-after");
        }
        given
    }

    /// The unattended-run plan, or an error when the options do not fit together.
    pub fn unattended(&self) -> Result<Unattended, String> {
        if self.screenshot.is_some() != self.screenshot_after.is_some() {
            return Err("--screenshot and --screenshot-after go together".to_owned());
        }
        if let (Some(shot), Some(exit)) = (self.screenshot_after, self.exit_after)
            && exit < shot
        {
            return Err(format!(
                "--exit-after {exit} is before --screenshot-after {shot}"
            ));
        }
        Ok(Unattended {
            screenshot_after_s: self.screenshot_after,
            screenshot: self.screenshot.clone(),
            exit_after_s: self.exit_after,
        })
    }
}

fn non_negative_seconds(text: &str) -> Result<f64, String> {
    let value: f64 = text
        .parse()
        .map_err(|_| format!("`{text}` is not a number of seconds"))?;
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(format!("{value} must be a finite number of seconds >= 0"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn options_must_fit_together() {
        let only_path = GuiArgs {
            screenshot: Some("a.png".into()),
            ..GuiArgs::default()
        };
        assert!(only_path.unattended().unwrap_err().contains("go together"));
        let early_exit = GuiArgs {
            screenshot: Some("a.png".into()),
            screenshot_after: Some(3.0),
            exit_after: Some(1.0),
        };
        assert!(early_exit.unattended().unwrap_err().contains("before"));
        assert!(non_negative_seconds("-1").is_err());
        assert!(non_negative_seconds("nan").is_err());
        assert!(non_negative_seconds("x").unwrap_err().contains("`x`"));
        assert_eq!(non_negative_seconds("2.5"), Ok(2.5));
    }
}
