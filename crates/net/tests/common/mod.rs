//! Shared pieces of the session tests: a two-character scene, a server on a thread, a lossy
//! UDP relay.

use std::collections::BinaryHeap;
use std::net::{SocketAddr, UdpSocket};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use kdcap_net::control::{ControlMessage, Welcome, decode_control};
use kdcap_net::{ClientConfig, ClientSource, Server, ServerConfig, ServerReport};

/// Two characters side by side, 3 m apart, both performed by the idle default script until a
/// client takes them over.
pub const TWO_CHARACTERS: &str = r#"(
    characters: [
        (name: "left", source: StandIn("default"), root: (offset_m: (-1.5, 0.0, 0.0))),
        (name: "right", source: StandIn("default"), root: (offset_m: (1.5, 0.0, 0.0))),
    ],
)"#;

/// Writes the scene into `dir`.
pub fn scene_file(dir: &Path) -> PathBuf {
    let path = dir.join("two.ron");
    std::fs::write(&path, TWO_CHARACTERS).unwrap();
    path
}

/// A bound server running on a thread.
pub struct RunningServer {
    pub addr: SocketAddr,
    pub token: String,
    pub fingerprint: String,
    pub thread: JoinHandle<ServerReport>,
}

/// Binds a server for the two-character scene (written into `dir`) on loopback and runs it
/// for `seconds`.
pub fn start_server(dir: &Path, seconds: f64) -> RunningServer {
    start_server_for(&scene_file(dir), dir, seconds)
}

/// Binds a server for `scene` on loopback (certificates in `dir`) and runs it for `seconds`.
pub fn start_server_for(scene: &Path, dir: &Path, seconds: f64) -> RunningServer {
    start_configured(scene, dir, seconds, |_| {})
}

/// [`start_server_for`] with the configuration changed by `change`.
pub fn start_configured(
    scene: &Path,
    dir: &Path,
    seconds: f64,
    change: impl FnOnce(&mut ServerConfig),
) -> RunningServer {
    let mut config = ServerConfig::new(scene.to_owned(), "127.0.0.1:0".parse().unwrap());
    config.cert_dir = dir.join("certs");
    change(&mut config);
    let server = Server::bind(&config).unwrap();
    let running = (
        server.local_addr(),
        server.token().to_owned(),
        server.fingerprint().to_owned(),
    );
    let thread = std::thread::spawn(move || server.run(seconds).unwrap());
    RunningServer {
        addr: running.0,
        token: running.1,
        fingerprint: running.2,
        thread,
    }
}

/// A client of `server` playing `character` with the built-in script `script`.
pub fn client(server: &RunningServer, character: &str, script: &str) -> ClientConfig {
    ClientConfig {
        server: server.addr,
        character: character.into(),
        token: server.token.clone(),
        fingerprint: server.fingerprint.clone(),
        source: ClientSource::Standin(script.into()),
        seconds: None,
        receiver_access: kdcap_mocap::ReceiverAccess::default(),
        source_rate_hz: None,
        view: None,
    }
}

/// A raw QUIC connection that joined (for tests that send their own datagrams).
pub struct RawClient {
    pub endpoint: quinn::Endpoint,
    pub connection: quinn::Connection,
    pub welcome: Welcome,
    /// The control stream, kept open for the session.
    pub control: (quinn::SendStream, quinn::RecvStream),
}

/// A raw QUIC connection to `server` that joined `character` with the server's token.
pub async fn raw_join(server: &RunningServer, character: &str) -> RawClient {
    let mut endpoint = quinn::Endpoint::client("127.0.0.1:0".parse().unwrap()).unwrap();
    endpoint.set_default_client_config(
        kdcap_net::tls::quic_client_config(&server.fingerprint).unwrap(),
    );
    let connection = endpoint
        .connect(server.addr, kdcap_net::tls::SERVER_NAME)
        .unwrap()
        .await
        .unwrap();
    let (mut send, mut recv) = connection.open_bi().await.unwrap();
    let join = ControlMessage::Join {
        token: server.token.clone(),
        character: character.into(),
        skeleton: None,
    };
    send.write_all(&join.encode().unwrap()).await.unwrap();
    let mut prefix = [0; 4];
    recv.read_exact(&mut prefix).await.unwrap();
    let mut body = vec![0; u32::from_le_bytes(prefix) as usize];
    recv.read_exact(&mut body).await.unwrap();
    let ControlMessage::Welcome(welcome) = decode_control(&body).unwrap() else {
        panic!("not welcomed");
    };
    RawClient {
        endpoint,
        connection,
        welcome,
        control: (send, recv),
    }
}

/// The hash the server sent for `step`, from its report's recent states.
pub fn server_hash_at(report: &ServerReport, step: u64) -> Option<&str> {
    report
        .recent_states
        .iter()
        .find(|s| s.step == step)
        .map(|s| s.state_hash.as_str())
}

/// xorshift64: reproducible randomness for the relay.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1_u64 << 53) as f64
    }
}

struct Delayed {
    due: Instant,
    order: u64,
    to_server: bool,
    bytes: Vec<u8>,
}

impl PartialEq for Delayed {
    fn eq(&self, other: &Self) -> bool {
        (self.due, self.order) == (other.due, other.order)
    }
}
impl Eq for Delayed {}
impl PartialOrd for Delayed {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Delayed {
    // Earliest due first out of the max-heap.
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        (other.due, other.order).cmp(&(self.due, self.order))
    }
}

/// A UDP relay between one client and the server that drops `loss` of the datagrams each
/// way and delays each by a uniform 0..`jitter` (so they also arrive out of order).
pub struct LossyRelay {
    pub addr: SocketAddr,
    pub dropped: Arc<AtomicU64>,
    pub forwarded: Arc<AtomicU64>,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl LossyRelay {
    pub fn start(server: SocketAddr, loss: f64, jitter: Duration, seed: u64) -> Self {
        let front = UdpSocket::bind("127.0.0.1:0").unwrap();
        let back = UdpSocket::bind("127.0.0.1:0").unwrap();
        back.connect(server).unwrap();
        front.set_nonblocking(true).unwrap();
        back.set_nonblocking(true).unwrap();
        let addr = front.local_addr().unwrap();
        let stop = Arc::new(AtomicBool::new(false));
        let dropped = Arc::new(AtomicU64::new(0));
        let forwarded = Arc::new(AtomicU64::new(0));
        let thread = {
            let (stop, dropped, forwarded) = (stop.clone(), dropped.clone(), forwarded.clone());
            std::thread::spawn(move || {
                let mut rng = Rng(seed);
                let mut queue = BinaryHeap::new();
                let mut client: Option<SocketAddr> = None;
                let mut buffer = vec![0_u8; 65_536];
                let mut order = 0_u64;
                while !stop.load(Ordering::Relaxed) {
                    let mut got_any = false;
                    let mut take =
                        |bytes: &[u8],
                         to_server: bool,
                         rng: &mut Rng,
                         queue: &mut BinaryHeap<Delayed>| {
                            if rng.next_f64() < loss {
                                dropped.fetch_add(1, Ordering::Relaxed);
                                return;
                            }
                            order += 1;
                            queue.push(Delayed {
                                due: Instant::now() + jitter.mul_f64(rng.next_f64()),
                                order,
                                to_server,
                                bytes: bytes.to_vec(),
                            });
                        };
                    while let Ok((len, from)) = front.recv_from(&mut buffer) {
                        client = Some(from);
                        take(&buffer[..len], true, &mut rng, &mut queue);
                        got_any = true;
                    }
                    while let Ok(len) = back.recv(&mut buffer) {
                        take(&buffer[..len], false, &mut rng, &mut queue);
                        got_any = true;
                    }
                    let now = Instant::now();
                    while queue.peek().is_some_and(|d| d.due <= now) {
                        let d = queue.pop().unwrap();
                        let sent = if d.to_server {
                            back.send(&d.bytes).is_ok()
                        } else {
                            client.is_some_and(|c| front.send_to(&d.bytes, c).is_ok())
                        };
                        if sent {
                            forwarded.fetch_add(1, Ordering::Relaxed);
                        }
                    }
                    if !got_any {
                        std::thread::sleep(Duration::from_micros(300));
                    }
                }
            })
        };
        Self {
            addr,
            dropped,
            forwarded,
            stop,
            thread: Some(thread),
        }
    }
}

impl Drop for LossyRelay {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}
