//! TLS for the QUIC sessions: the server's self-signed certificate (made on first run, kept in
//! a folder), its fingerprint, and the client's verifier that trusts exactly one fingerprint.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use rustls::client::danger::{HandshakeSignatureValid, ServerCertVerified, ServerCertVerifier};
use rustls::crypto::{CryptoProvider, WebPkiSupportedAlgorithms};
use rustls::pki_types::{CertificateDer, PrivateKeyDer, PrivatePkcs8KeyDer, ServerName, UnixTime};
use rustls::{DigitallySignedStruct, SignatureScheme};

use crate::NetError;

/// The ALPN protocol name both sides insist on.
pub const ALPN: &[u8] = b"kdcap/1";
/// The server name the certificate is made for and clients ask for.
pub const SERVER_NAME: &str = "kdcap";

const CERT_FILE: &str = "server-cert.der";
const KEY_FILE: &str = "server-key.der";

/// The server's certificate and private key.
#[derive(Debug)]
pub struct ServerIdentity {
    /// The certificate (DER).
    pub cert: CertificateDer<'static>,
    key: PrivatePkcs8KeyDer<'static>,
}

/// SHA-256 of `der`, lower-case hex: what `--trust-fingerprint` takes.
pub fn fingerprint(der: &[u8]) -> String {
    hex(ring::digest::digest(&ring::digest::SHA256, der).as_ref())
}

fn hex(bytes: &[u8]) -> String {
    use std::fmt::Write as _;
    bytes
        .iter()
        .fold(String::with_capacity(2 * bytes.len()), |mut s, b| {
            let _ = write!(s, "{b:02x}");
            s
        })
}

/// Where certificates live when no folder is given: `$XDG_DATA_HOME/kdcap`, else
/// `$HOME/.local/share/kdcap`, else `./.kdcap`.
pub fn default_cert_dir() -> PathBuf {
    if let Some(dir) = std::env::var_os("XDG_DATA_HOME").filter(|d| !d.is_empty()) {
        return PathBuf::from(dir).join("kdcap");
    }
    if let Some(home) = std::env::var_os("HOME").filter(|d| !d.is_empty()) {
        return PathBuf::from(home).join(".local/share/kdcap");
    }
    PathBuf::from(".kdcap")
}

fn io_error(path: &Path, source: std::io::Error) -> NetError {
    NetError::Io {
        path: path.to_owned(),
        source,
    }
}

impl ServerIdentity {
    /// Loads the certificate and key from `dir`, or makes a self-signed pair there on first
    /// run (the key file readable by its owner only).
    pub fn load_or_create(dir: &Path) -> Result<Self, NetError> {
        let cert_path = dir.join(CERT_FILE);
        let key_path = dir.join(KEY_FILE);
        if cert_path.exists() && key_path.exists() {
            let cert = std::fs::read(&cert_path).map_err(|e| io_error(&cert_path, e))?;
            let key = std::fs::read(&key_path).map_err(|e| io_error(&key_path, e))?;
            return Ok(Self {
                cert: CertificateDer::from(cert),
                key: PrivatePkcs8KeyDer::from(key),
            });
        }
        let made = rcgen::generate_simple_self_signed(vec![SERVER_NAME.to_owned()])
            .map_err(|e| NetError::Tls(format!("making the certificate: {e}")))?;
        std::fs::create_dir_all(dir).map_err(|e| io_error(dir, e))?;
        let cert = made.cert.der().to_vec();
        let key = made.key_pair.serialize_der();
        write_private(&key_path, &key)?;
        std::fs::write(&cert_path, &cert).map_err(|e| io_error(&cert_path, e))?;
        tracing::info!(dir = %dir.display(), "made a new server certificate");
        Ok(Self {
            cert: CertificateDer::from(cert),
            key: PrivatePkcs8KeyDer::from(key),
        })
    }

    /// SHA-256 hex of the certificate.
    pub fn fingerprint(&self) -> String {
        fingerprint(&self.cert)
    }

    /// The QUIC server configuration presenting this certificate (TLS 1.3, ALPN `kdcap/1`).
    pub(crate) fn quic_server_config(&self) -> Result<quinn::ServerConfig, NetError> {
        let tls = |e: rustls::Error| NetError::Tls(e.to_string());
        let mut config = rustls::ServerConfig::builder_with_provider(provider())
            .with_protocol_versions(&[&rustls::version::TLS13])
            .map_err(tls)?
            .with_no_client_auth()
            .with_single_cert(
                vec![self.cert.clone()],
                PrivateKeyDer::Pkcs8(self.key.clone_key()),
            )
            .map_err(tls)?;
        config.alpn_protocols = vec![ALPN.to_vec()];
        let crypto = quinn::crypto::rustls::QuicServerConfig::try_from(config)
            .map_err(|e| NetError::Tls(e.to_string()))?;
        Ok(quinn::ServerConfig::with_crypto(Arc::new(crypto)))
    }
}

#[cfg(unix)]
fn write_private(path: &Path, bytes: &[u8]) -> Result<(), NetError> {
    use std::io::Write as _;
    use std::os::unix::fs::OpenOptionsExt as _;
    let mut file = std::fs::OpenOptions::new()
        .write(true)
        .create(true)
        .truncate(true)
        .mode(0o600)
        .open(path)
        .map_err(|e| io_error(path, e))?;
    file.write_all(bytes).map_err(|e| io_error(path, e))
}

#[cfg(not(unix))]
fn write_private(path: &Path, bytes: &[u8]) -> Result<(), NetError> {
    std::fs::write(path, bytes).map_err(|e| io_error(path, e))
}

fn provider() -> Arc<CryptoProvider> {
    #[expect(
        deprecated,
        reason = "ring has no post-quantum key exchange; the classical suites are what we need"
    )]
    Arc::new(rustls::crypto::ring::default_provider())
}

/// Trusts exactly the server certificate whose SHA-256 is the pinned fingerprint (any name,
/// any issuer: the certificate is self-signed); signatures are still checked against it.
#[derive(Debug)]
struct PinnedCertificate {
    fingerprint: String,
    algorithms: WebPkiSupportedAlgorithms,
}

impl ServerCertVerifier for PinnedCertificate {
    fn verify_server_cert(
        &self,
        end_entity: &CertificateDer<'_>,
        _intermediates: &[CertificateDer<'_>],
        _server_name: &ServerName<'_>,
        _ocsp_response: &[u8],
        _now: UnixTime,
    ) -> Result<ServerCertVerified, rustls::Error> {
        let found = fingerprint(end_entity);
        if found == self.fingerprint {
            Ok(ServerCertVerified::assertion())
        } else {
            tracing::warn!(expected = %self.fingerprint, %found, "server certificate not trusted");
            Err(rustls::Error::General(format!(
                "server certificate fingerprint {found} is not the trusted {}",
                self.fingerprint
            )))
        }
    }

    fn verify_tls12_signature(
        &self,
        message: &[u8],
        cert: &CertificateDer<'_>,
        dss: &DigitallySignedStruct,
    ) -> Result<HandshakeSignatureValid, rustls::Error> {
        rustls::crypto::verify_tls12_signature(message, cert, dss, &self.algorithms)
    }

    fn verify_tls13_signature(
        &self,
        message: &[u8],
        cert: &CertificateDer<'_>,
        dss: &DigitallySignedStruct,
    ) -> Result<HandshakeSignatureValid, rustls::Error> {
        rustls::crypto::verify_tls13_signature(message, cert, dss, &self.algorithms)
    }

    fn supported_verify_schemes(&self) -> Vec<SignatureScheme> {
        self.algorithms.supported_schemes()
    }
}

/// Checks a fingerprint's form: 64 hex digits (any case; `:` separators allowed).
pub fn parse_fingerprint(text: &str) -> Result<String, NetError> {
    let hex: String = text
        .chars()
        .filter(|c| *c != ':')
        .map(|c| c.to_ascii_lowercase())
        .collect();
    if hex.len() == 64 && hex.chars().all(|c| c.is_ascii_hexdigit()) {
        Ok(hex)
    } else {
        Err(NetError::BadFingerprint(text.to_owned()))
    }
}

/// The QUIC client configuration that trusts only the certificate with `fingerprint`
/// (TLS 1.3, ALPN `kdcap/1`; connect with server name [`SERVER_NAME`]).
pub fn quic_client_config(fingerprint: &str) -> Result<quinn::ClientConfig, NetError> {
    let provider = provider();
    let verifier = PinnedCertificate {
        fingerprint: parse_fingerprint(fingerprint)?,
        algorithms: provider.signature_verification_algorithms,
    };
    let mut config = rustls::ClientConfig::builder_with_provider(provider)
        .with_protocol_versions(&[&rustls::version::TLS13])
        .map_err(|e| NetError::Tls(e.to_string()))?
        .dangerous()
        .with_custom_certificate_verifier(Arc::new(verifier))
        .with_no_client_auth();
    config.alpn_protocols = vec![ALPN.to_vec()];
    let crypto = quinn::crypto::rustls::QuicClientConfig::try_from(config)
        .map_err(|e| NetError::Tls(e.to_string()))?;
    Ok(quinn::ClientConfig::new(Arc::new(crypto)))
}

/// A fresh random session token: 128 bits, hex.
pub fn random_token() -> Result<String, NetError> {
    use ring::rand::SecureRandom as _;
    let mut bytes = [0_u8; 16];
    ring::rand::SystemRandom::new()
        .fill(&mut bytes)
        .map_err(|_| NetError::Tls("no system randomness for the token".into()))?;
    Ok(hex(&bytes))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_certificate_is_made_once_and_kept() {
        let dir = tempfile::tempdir().unwrap();
        let first = ServerIdentity::load_or_create(dir.path()).unwrap();
        let again = ServerIdentity::load_or_create(dir.path()).unwrap();
        assert_eq!(first.fingerprint(), again.fingerprint());
        assert_eq!(first.fingerprint().len(), 64);
        let other = ServerIdentity::load_or_create(&dir.path().join("other")).unwrap();
        assert_ne!(first.fingerprint(), other.fingerprint());
        first.quic_server_config().unwrap();
    }

    #[test]
    fn fingerprints_are_checked_for_form() {
        let hex = "AB".repeat(32);
        assert_eq!(parse_fingerprint(&hex).unwrap(), "ab".repeat(32));
        let colons = vec!["ab"; 32].join(":");
        assert_eq!(parse_fingerprint(&colons).unwrap(), "ab".repeat(32));
        assert!(parse_fingerprint("abc").is_err());
        assert!(parse_fingerprint(&"zz".repeat(32)).is_err());
        assert_eq!(
            fingerprint(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }

    #[test]
    fn tokens_are_random_hex() {
        let a = random_token().unwrap();
        assert_eq!(a.len(), 32);
        assert_ne!(a, random_token().unwrap());
    }
}
