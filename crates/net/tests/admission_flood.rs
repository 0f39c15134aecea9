//! Legitimate joins succeed while forged QUIC Initial packets arrive (all on 127.0.0.1,
//! bounded in count and time). Two kinds of forgery, each from its own socket that never
//! answers: genuine client Initials (a real TLS `ClientHello` each, captured from a quinn
//! client pointed at a dead socket) replayed at the server, which a server without address
//! validation must treat as new connections; and 1200-byte datagrams shaped like Initials
//! (long header 0xC0, version 1, random connection ids and payload), which fail decryption.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

#[expect(dead_code, reason = "these tests use only some of the shared helpers")]
mod common;

use std::net::{SocketAddr, UdpSocket};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

use common::{Rng, client, start_server};
use kdcap_net::run_client;

/// Forged Initials of each kind per second (the attack was 16 every 2 s).
const FORGED_PER_SECOND: usize = 16;
/// The flood stops after this long whatever happens.
const FLOOD_FOR: Duration = Duration::from_secs(12);
/// Legitimate joins made one after the other during the flood.
const JOINS: usize = 8;

/// `count` genuine client Initials, each opening a connection of its own (distinct
/// connection ids), captured from a quinn client connecting to a socket that never answers.
fn captured_initials(fingerprint: &str, count: usize) -> Vec<Vec<u8>> {
    let sink = UdpSocket::bind("127.0.0.1:0").unwrap();
    sink.set_read_timeout(Some(Duration::from_secs(2))).unwrap();
    let to = sink.local_addr().unwrap();
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    let _guard = runtime.enter();
    let mut endpoint = quinn::Endpoint::client("127.0.0.1:0".parse().unwrap()).unwrap();
    endpoint.set_default_client_config(kdcap_net::tls::quic_client_config(fingerprint).unwrap());
    let mut buffer = vec![0; 2048];
    let mut initials = Vec::with_capacity(count);
    let mut connecting = Vec::with_capacity(count);
    while initials.len() < count {
        connecting.push(endpoint.connect(to, kdcap_net::tls::SERVER_NAME).unwrap());
        // Let the endpoint driver send the Initial.
        runtime.block_on(tokio::time::sleep(Duration::from_millis(1)));
        let (len, _) = sink.recv_from(&mut buffer).unwrap();
        assert!(len >= 1200 && buffer[0] & 0xF0 == 0xC0, "{len} bytes");
        initials.push(buffer[..len].to_vec());
        // A retransmission of an earlier one may follow; skip datagrams seen already.
        sink.set_nonblocking(true).unwrap();
        while sink.recv_from(&mut buffer).is_ok() {}
        sink.set_nonblocking(false).unwrap();
    }
    endpoint.close(0_u32.into(), b"captured");
    initials
}

/// A datagram shaped like a QUIC v1 Initial: long header, random ids and payload, 1200 bytes.
fn shaped_initial(rng: &mut Rng) -> Vec<u8> {
    let mut random =
        |n: usize| -> Vec<u8> { (0..n).map(|_| (rng.next_f64() * 256.0) as u8).collect() };
    let mut d = vec![0xC0 | (random(1)[0] & 0x03)];
    d.extend_from_slice(&1_u32.to_be_bytes());
    d.push(8);
    d.extend(random(8));
    d.push(8);
    d.extend(random(8));
    // No token; a 2-byte length (varint) covering the rest.
    d.push(0);
    let rest = 1200 - d.len() - 2;
    d.extend_from_slice(&(0x4000_u16 | rest as u16).to_be_bytes());
    d.extend(random(rest));
    d
}

/// Sends the forged Initials at `server` until `stop` (or [`FLOOD_FOR`]): each from a fresh
/// socket that is kept open but never read; counts the genuine and the shaped ones sent.
fn flood(server: SocketAddr, mut genuine: Vec<Vec<u8>>, stop: &AtomicBool, sent: &[AtomicU64; 2]) {
    let mut rng = Rng(0x5eed);
    let mut sockets = Vec::new();
    let started = Instant::now();
    while !stop.load(Ordering::Relaxed) && started.elapsed() < FLOOD_FOR {
        for _ in 0..FORGED_PER_SECOND {
            for (kind, datagram) in [genuine.pop(), Some(shaped_initial(&mut rng))]
                .into_iter()
                .enumerate()
            {
                let Some(datagram) = datagram else { continue };
                let socket = UdpSocket::bind("127.0.0.1:0").unwrap();
                socket.send_to(&datagram, server).unwrap();
                sockets.push(socket);
                sent[kind].fetch_add(1, Ordering::Relaxed);
            }
        }
        std::thread::sleep(Duration::from_secs(1));
    }
}

#[test]
fn legitimate_joins_succeed_while_forged_initials_arrive() {
    let dir = tempfile::tempdir().unwrap();
    let server = start_server(dir.path(), 14.0);
    let genuine = captured_initials(&server.fingerprint, FORGED_PER_SECOND * 13);
    let stop = Arc::new(AtomicBool::new(false));
    let sent = Arc::new([AtomicU64::new(0), AtomicU64::new(0)]);
    let flooder = {
        let (stop, sent, addr) = (stop.clone(), sent.clone(), server.addr);
        std::thread::spawn(move || flood(addr, genuine, &stop, &sent))
    };
    // Let the flood build up (at 3 s idle timeout, a server that keeps state for each
    // Initial holds about 48 half-open connections from here on).
    std::thread::sleep(Duration::from_secs(2));
    let mut outcomes = Vec::new();
    for k in 0..JOINS {
        let mut config = client(&server, ["left", "right"][k % 2], "default");
        config.seconds = Some(0.5);
        outcomes.push(run_client(&config).map(|r| r.end_reason));
    }
    stop.store(true, Ordering::Relaxed);
    flooder.join().unwrap();
    let report = server.thread.join().unwrap();
    let joined = outcomes
        .iter()
        .filter(|o| matches!(o, Ok(reason) if reason == "seconds elapsed"))
        .count();
    let [genuine, shaped] = [0, 1].map(|k| sent[k].load(Ordering::Relaxed));
    println!(
        "{joined} of {JOINS} legitimate joins succeeded while {genuine} replayed genuine and {shaped} shaped Initials arrived; outcomes {outcomes:?}; refusals {:?}",
        report.refusals
    );
    assert!(genuine.min(shaped) >= 3 * FORGED_PER_SECOND as u64);
    assert_eq!(joined, JOINS, "{outcomes:?}");
    // Every replayed Initial (and every legitimate first attempt) was answered with a Retry
    // and left no state behind.
    println!("retries sent: {}", report.retries_sent);
    assert!(
        report.retries_sent >= genuine + JOINS as u64,
        "{}",
        report.retries_sent
    );
}
