//! `--bind` and `--allow-sender`: where the live UDP/VMC receivers listen and whom they hear.
//! The receivers are unauthenticated, so by default they bind loopback and hear loopback
//! senders only; another interface needs the senders named (or `--allow-sender any`).

use std::net::IpAddr;

use clap::Args;
use kdcap_mocap::ReceiverAccess;

use crate::failure::InputResult as _;

/// The receivers' options.
#[derive(Args, Debug, Clone, Default)]
pub struct ReceiverArgs {
    /// The address the live UDP/VMC receivers bind (default 127.0.0.1; 0.0.0.0 for every
    /// interface). The receivers are unauthenticated: beyond loopback, name the senders.
    #[arg(long, value_name = "IP")]
    pub bind: Option<IpAddr>,
    /// A sender the receivers accept besides loopback (repeatable), or `any`; datagrams from
    /// others are dropped and counted (`foreign_sender`). Needed with a non-loopback --bind.
    #[arg(long = "allow-sender", value_name = "IP|any", value_parser = parse_sender)]
    pub allow_senders: Vec<String>,
}

fn parse_sender(text: &str) -> Result<String, String> {
    kdcap_mocap::AllowedSenders::parse(&[text])
        .map(|_| text.to_owned())
        .map_err(|e| e.to_string())
}

impl ReceiverArgs {
    /// The receivers' bind address and allow-list, or why the flags do not go together.
    pub fn access(&self) -> anyhow::Result<ReceiverAccess> {
        ReceiverAccess::from_flags(self.bind, &self.allow_senders).bad_input()
    }
}
