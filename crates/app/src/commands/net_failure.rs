//! Which failures of a networked session are the user's input (exit status 2): a refused join
//! (token, character), a fingerprint or option that is wrong, a scene or source that does not
//! load; the rest (sockets, connections, the protocol) are runtime failures (exit status 1).

use kdcap_net::NetError;

use crate::failure::as_bad_input;

/// `err` as the CLI reports it, marked as bad input where it is one.
pub(super) fn classified(err: NetError) -> anyhow::Error {
    let input = matches!(
        err,
        NetError::Refused(_)
            | NetError::BadFingerprint(_)
            | NetError::BadOption { .. }
            | NetError::Scene(_)
            | NetError::Source(_)
    );
    if input { as_bad_input(err) } else { err.into() }
}
