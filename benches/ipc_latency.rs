//! Input latency across processes: from a publisher writing an `InputSample` into shared
//! memory (iceoryx2) in one process to the controller's side of another process having it as
//! its validated command (received, checked by the input guard, handed out).
//!
//! `cargo bench --bench ipc_latency` (a dedicated binary: criterion times closures in one
//! process). The bench starts itself a second time as the publisher; both processes share a
//! schedule on `CLOCK_MONOTONIC` (the system-wide clock): sample k is due at `start + k·interval`.
//! The publisher sleeps to each due time, stamps the sample with the clock and sends it; the
//! receiver sleeps to shortly before it (`IPC_LATENCY_LEAD_US`), then polls its subscriber, and
//! on the sample runs `InputGuard::offer` and `InputGuard::command` and reads the clock again.
//! Latency = that reading minus the sender's stamp. Sleeping between samples keeps both
//! processes light, as the live loop is: a receiver that spins all the time loses its core to
//! any other busy process and measures the scheduler instead. Prints median, p90, p99, p99.9
//! and max.
//!
//! With two or more CPUs allowed, the receiver is pinned to the first and the publisher to the
//! second (`sched_setaffinity`), as one would place a controller and its input driver: left
//! to themselves, the two can land on one CPU, and the woken publisher then waits for the
//! polling receiver's time slice (p99 of 100 µs and more here). `IPC_LATENCY_PIN=0` turns it off.
//!
//! Environment: `IPC_LATENCY_SAMPLES` (default 20 000), `IPC_LATENCY_INTERVAL_US` (default
//! 500), `IPC_LATENCY_LEAD_US` (default 50), `IPC_LATENCY_PIN` (default 1).

use std::process::{Command, Stdio};

use headsteer::live::clock::monotonic_ns;
use headsteer::live::{GuardSettings, InputGuard, InputSample, ipc};

fn env_or(name: &str, default: u64) -> u64 {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

/// The first two CPUs this process may run on, if pinning is on and there are two.
fn two_cpus() -> Option<(usize, usize)> {
    if std::env::var("IPC_LATENCY_PIN").is_ok_and(|v| v == "0") {
        return None;
    }
    let set = rustix::thread::sched_getaffinity(None).ok()?;
    let mut cpus = (0..rustix::thread::CpuSet::MAX_CPU).filter(|&c| set.is_set(c));
    Some((cpus.next()?, cpus.next()?))
}

/// Pins this process to `cpu`; false if that failed.
fn pin(cpu: usize) -> bool {
    let mut set = rustix::thread::CpuSet::new();
    set.set(cpu);
    rustix::thread::sched_setaffinity(None, &set).is_ok()
}

fn publisher(prefix: &str, start_ns: u64, n: u64, interval_us: u64) {
    let node = ipc::node("headsteer-bench-pub").unwrap();
    let publisher = ipc::input_publisher(&node, prefix).unwrap();
    for k in 1..=n {
        // Absolute deadlines, so the rate holds.
        headsteer::live::clock::sleep_until(start_ns + k * interval_us * 1000);
        let axes = [0.1, -0.2, 0.3, -0.4, 0.5, (k % 100) as f64 / 100.0];
        let sample = InputSample::new(&headsteer::Command::new(axes), k, monotonic_ns());
        ipc::send(&publisher, sample).unwrap();
    }
}

fn percentile(sorted: &[u64], p: f64) -> f64 {
    let i = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted[i] as f64 / 1000.0
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() >= 7 && args[1] == "--publisher" {
        let num = |i: usize| args[i].parse::<u64>().unwrap();
        if let Ok(cpu) = args[6].parse::<usize>() {
            pin(cpu);
        }
        publisher(&args[2], num(3), num(4), num(5));
        return;
    }
    let n = env_or("IPC_LATENCY_SAMPLES", 20_000);
    let interval_us = env_or("IPC_LATENCY_INTERVAL_US", 500).max(10);
    let lead_ns = env_or("IPC_LATENCY_LEAD_US", 50) * 1000;
    let prefix = format!("headsteer-bench-{}", std::process::id());
    let node = ipc::node("headsteer-bench-sub").unwrap();
    let sub = ipc::input_subscriber(&node, &prefix).unwrap();
    let mut guard = InputGuard::new(GuardSettings::default());

    let cpus = two_cpus().filter(|&(rx, _)| pin(rx));
    let publisher_cpu = cpus.map_or("-".to_string(), |(_, tx)| tx.to_string());
    // Time for the publisher process to start and connect before its first sample.
    let start_ns = monotonic_ns() + 500_000_000;
    let mut child = Command::new(std::env::current_exe().unwrap())
        .args(["--publisher", &prefix])
        .args([start_ns, n, interval_us].map(|v| v.to_string()))
        .arg(&publisher_cpu)
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    // (latency, whether the receiver was already polling when the sample was stamped).
    let mut latencies: Vec<(u64, bool)> = Vec::with_capacity(n as usize);
    let mut refused = 0u64;
    let mut last_seq = 0u64;
    let interval_ns = interval_us * 1000;
    let mut k = 1;
    while k <= n {
        // Sleep to just before sample k is due, then poll until it (or a later one) is in.
        let due = start_ns + k * interval_ns;
        headsteer::live::clock::sleep_until(due.saturating_sub(lead_ns));
        let polling_since = monotonic_ns();
        let give_up = due + 10 * interval_ns;
        while last_seq < k && monotonic_ns() <= give_up {
            ipc::drain(&sub, |s| {
                let now = monotonic_ns();
                if guard.offer(s, now).is_err() {
                    refused += 1;
                }
                let cmd = guard.command(now);
                let seen = monotonic_ns();
                std::hint::black_box(cmd);
                latencies
                    .push((seen.saturating_sub(s.timestamp_ns), s.timestamp_ns >= polling_since));
                last_seq = last_seq.max(s.sequence);
            })
            .unwrap();
            std::hint::spin_loop();
        }
        if last_seq < k && child.try_wait().unwrap().is_some() {
            break; // the publisher is gone
        }
        // Sample k missing (overwritten while this process was descheduled): go on.
        k = last_seq.max(k) + 1;
    }
    let _ = child.wait();
    let received = latencies.len();
    // The first samples include connecting and warming caches.
    let warm = latencies.split_off(latencies.len().min(100));
    let mut sorted: Vec<u64> = warm.iter().map(|l| l.0).collect();
    sorted.sort_unstable();
    assert!(!sorted.is_empty(), "no samples received");
    let mut polling: Vec<u64> = warm.iter().filter(|l| l.1).map(|l| l.0).collect();
    polling.sort_unstable();
    println!(
        "ipc_latency: publish (process A) -> validated command (process B), {received} of {n} \
         samples received at {interval_us} us intervals, {refused} refused, {}",
        match cpus {
            Some((rx, tx)) => format!("receiver on CPU {rx}, publisher on CPU {tx}"),
            None => "not pinned".to_string(),
        }
    );
    println!(
        "  median {:.2} us   p90 {:.2} us   p99 {:.2} us   p99.9 {:.2} us   max {:.2} us",
        percentile(&sorted, 0.5),
        percentile(&sorted, 0.9),
        percentile(&sorted, 0.99),
        percentile(&sorted, 0.999),
        *sorted.last().unwrap() as f64 / 1000.0
    );
    // Where the tail comes from: a sample stamped before the receiver woke up waited for the
    // scheduler, not for the transport.
    if !polling.is_empty() {
        println!(
            "  receiver already polling when the sample was sent: {} of {} samples, median {:.2} us, \
             p99 {:.2} us, max {:.2} us; the other {} waited for the receiver to wake up",
            polling.len(),
            sorted.len(),
            percentile(&polling, 0.5),
            percentile(&polling, 0.99),
            *polling.last().unwrap() as f64 / 1000.0,
            sorted.len() - polling.len()
        );
    }
}
