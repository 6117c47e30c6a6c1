//! The iceoryx2 services: names, quality of service, and opening them robustly.
//!
//! Both services are publish-subscribe over shared memory (`ipc::Service`), opened with
//! `open_or_create` and the same settings by every participant (Rust or Python), so whoever
//! starts first creates them:
//!
//! | service | payload | publishers | subscribers | subscriber buffer | history |
//! |---|---|---|---|---|---|
//! | `<prefix>/input` | [`InputSample`] | 4 | 8 | 4 | 0 |
//! | `<prefix>/state` | [`StateSample`] | 2 | 8 | 4 | 1 |
//!
//! Overflow is "safe" (the oldest sample in a full subscriber buffer is replaced): a slow
//! reader sees the latest samples, never blocks a writer. A process killed with `kill -9`
//! leaves its shared memory behind (`/dev/shm/iox2_*`, `/tmp/iceoryx2/`); creating a node
//! removes the resources of dead nodes first, and [`open_service`] retries while another
//! process is creating or cleaning a service.

use std::time::{Duration, Instant};

use iceoryx2::node::NodeView;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::*;
use iceoryx2::service::port_factory::publish_subscribe::PortFactory as PubSubFactory;

use super::LiveError;
use super::payload::{InputSample, StateSample};

/// Default service prefix: `headsteer/input`, `headsteer/state`.
pub const DEFAULT_PREFIX: &str = "headsteer";

/// Quality of service of one publish-subscribe service.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Qos {
    /// Publishers at once.
    pub max_publishers: usize,
    /// Subscribers at once.
    pub max_subscribers: usize,
    /// Samples a subscriber buffers.
    pub subscriber_buffer: usize,
    /// Samples a new subscriber receives from before it connected.
    pub history: usize,
}

/// `<prefix>/input`.
pub const INPUT_QOS: Qos =
    Qos { max_publishers: 4, max_subscribers: 8, subscriber_buffer: 4, history: 0 };
/// `<prefix>/state`.
pub const STATE_QOS: Qos =
    Qos { max_publishers: 2, max_subscribers: 8, subscriber_buffer: 4, history: 1 };

/// Longest accepted service prefix, characters.
pub const MAX_PREFIX_LEN: usize = 200;

/// Checks a service prefix: 1 to [`MAX_PREFIX_LEN`] characters, ASCII letters, digits, `-`,
/// `_`, `.` and `/` (iceoryx2 itself would take spaces and control characters).
pub fn check_prefix(prefix: &str) -> Result<(), LiveError> {
    let ok = |c: char| c.is_ascii_alphanumeric() || "-_./".contains(c);
    if prefix.is_empty() || prefix.len() > MAX_PREFIX_LEN || !prefix.chars().all(ok) {
        return Err(LiveError::Settings(format!(
            "service prefix {prefix:?}: expected 1 to {MAX_PREFIX_LEN} of A-Z a-z 0-9 - _ . /"
        )));
    }
    Ok(())
}

/// The input service's name.
pub fn input_service(prefix: &str) -> String {
    format!("{prefix}/input")
}

/// The state service's name.
pub fn state_service(prefix: &str) -> String {
    format!("{prefix}/state")
}

/// A publisher of input samples.
pub type InputPublisher = Publisher<ipc::Service, InputSample, ()>;
/// A subscriber to input samples.
pub type InputSubscriber = Subscriber<ipc::Service, InputSample, ()>;
/// A publisher of state samples.
pub type StatePublisher = Publisher<ipc::Service, StateSample, ()>;
/// A subscriber to state samples.
pub type StateSubscriber = Subscriber<ipc::Service, StateSample, ()>;

fn ipc_err(what: &str, e: impl std::fmt::Debug) -> LiveError {
    LiveError::Ipc(format!("{what}: {e:?}"))
}

/// Removes the resources that processes killed before they could clean up left behind
/// (`kill -9`, a crash); returns how many dead nodes were removed.
pub fn remove_dead_nodes() -> Result<usize, LiveError> {
    let mut removed = 0;
    Node::<ipc::Service>::list(Config::global_config(), |state| {
        if let NodeState::Dead(view) = state
            && view.try_remove_stale_resources().is_ok()
        {
            removed += 1;
        }
        CallbackProgression::Continue
    })
    .map_err(|e| ipc_err("listing iceoryx2 nodes", e))?;
    Ok(removed)
}

/// Counts the dead nodes whose resources are still there (diagnostics and tests).
pub fn dead_nodes() -> Result<usize, LiveError> {
    let mut dead = 0;
    Node::<ipc::Service>::list(Config::global_config(), |state| {
        if let NodeState::Dead(_) = state {
            dead += 1;
        }
        CallbackProgression::Continue
    })
    .map_err(|e| ipc_err("listing iceoryx2 nodes", e))?;
    Ok(dead)
}

/// An iceoryx2 node named `name` (letters, digits, `-`, `_`). Creating it removes the
/// stale resources of dead nodes (default iceoryx2 config; no config file is needed). It
/// handles SIGINT and SIGTERM: see [`termination_requested`].
pub fn node(name: &str) -> Result<Node<ipc::Service>, LiveError> {
    let node_name = NodeName::new(name).map_err(|e| ipc_err("node name", e))?;
    let node = NodeBuilder::new()
        .name(&node_name)
        .signal_handling_mode(SignalHandlingMode::HandleTerminationRequests)
        .create::<ipc::Service>()
        .map_err(|e| ipc_err("creating the iceoryx2 node", e))?;
    // Also clean explicitly (a no-op when nothing is dead); registers the signal handlers.
    let _ = node.try_cleanup_dead_nodes();
    let _ = node.wait(Duration::ZERO);
    Ok(node)
}

/// Whether SIGINT or SIGTERM arrived since the last call (each signal is reported once).
pub fn termination_requested(node: &Node<ipc::Service>) -> bool {
    node.wait(Duration::ZERO).is_err()
}

/// Opens (or creates) the publish-subscribe service `name` with `qos`, retrying for up to
/// 2 s while another process creates, removes or cleans it.
pub fn open_service<T: std::fmt::Debug + ZeroCopySend>(
    node: &Node<ipc::Service>,
    name: &str,
    qos: Qos,
) -> Result<PubSubFactory<ipc::Service, T, ()>, LiveError> {
    let service_name = ServiceName::new(name).map_err(|e| ipc_err("service name", e))?;
    let t0 = Instant::now();
    loop {
        let r = node
            .service_builder(&service_name)
            .publish_subscribe::<T>()
            .max_publishers(qos.max_publishers)
            .max_subscribers(qos.max_subscribers)
            .subscriber_max_buffer_size(qos.subscriber_buffer)
            .history_size(qos.history)
            .enable_safe_overflow(true)
            .open_or_create();
        match r {
            Ok(s) => return Ok(s),
            Err(e) if t0.elapsed() < Duration::from_secs(2) => {
                let _ = e;
                let _ = node.try_cleanup_dead_nodes();
                std::thread::sleep(Duration::from_millis(10));
            }
            Err(e) => return Err(ipc_err(&format!("opening the service {name}"), e)),
        }
    }
}

/// Retries `make` (a port creation) for up to 2 s, cleaning dead nodes in between: a
/// service can be full of ports of killed processes until they are removed.
fn with_retry<P, E: std::fmt::Debug>(
    node: &Node<ipc::Service>,
    what: &str,
    mut make: impl FnMut() -> Result<P, E>,
) -> Result<P, LiveError> {
    let t0 = Instant::now();
    loop {
        match make() {
            Ok(p) => return Ok(p),
            Err(_) if t0.elapsed() < Duration::from_secs(2) => {
                let _ = node.try_cleanup_dead_nodes();
                std::thread::sleep(Duration::from_millis(10));
            }
            Err(e) => return Err(ipc_err(what, e)),
        }
    }
}

/// A subscriber to `<prefix>/input`.
pub fn input_subscriber(
    node: &Node<ipc::Service>,
    prefix: &str,
) -> Result<InputSubscriber, LiveError> {
    let name = input_service(prefix);
    let service = open_service::<InputSample>(node, &name, INPUT_QOS)?;
    with_retry(node, &format!("subscribing to {name}"), || service.subscriber_builder().create())
}

/// A publisher on `<prefix>/input`.
pub fn input_publisher(
    node: &Node<ipc::Service>,
    prefix: &str,
) -> Result<InputPublisher, LiveError> {
    let name = input_service(prefix);
    let service = open_service::<InputSample>(node, &name, INPUT_QOS)?;
    with_retry(node, &format!("publishing on {name}"), || service.publisher_builder().create())
}

/// A subscriber to `<prefix>/state`.
pub fn state_subscriber(
    node: &Node<ipc::Service>,
    prefix: &str,
) -> Result<StateSubscriber, LiveError> {
    let name = state_service(prefix);
    let service = open_service::<StateSample>(node, &name, STATE_QOS)?;
    with_retry(node, &format!("subscribing to {name}"), || service.subscriber_builder().create())
}

/// A publisher on `<prefix>/state`.
pub fn state_publisher(
    node: &Node<ipc::Service>,
    prefix: &str,
) -> Result<StatePublisher, LiveError> {
    let name = state_service(prefix);
    let service = open_service::<StateSample>(node, &name, STATE_QOS)?;
    with_retry(node, &format!("publishing on {name}"), || service.publisher_builder().create())
}

/// Another live process, by its iceoryx2 node.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OtherProcess {
    /// Its process id.
    pub pid: i64,
    /// Its executable.
    pub executable: String,
    /// Its iceoryx2 node name.
    pub node: String,
}

/// The first process other than `node`'s that publishes on `<prefix>/state` and is alive:
/// another controller on the same prefix. Publishers of dead nodes (a crashed or killed
/// `headsteer live`; their resources are removed when a node is created) never count, so a
/// stale entry cannot block a restart.
pub fn other_state_publisher(
    node: &Node<ipc::Service>,
    prefix: &str,
) -> Result<Option<OtherProcess>, LiveError> {
    let name = state_service(prefix);
    let service = open_service::<StateSample>(node, &name, STATE_QOS)?;
    let mut others = Vec::new();
    service.dynamic_config().list_publishers(|p| {
        if p.node_id != *node.id() {
            others.push(p.node_id);
        }
        CallbackProgression::Continue
    });
    if others.is_empty() {
        return Ok(None);
    }
    let mut found = None;
    Node::<ipc::Service>::list(Config::global_config(), |state| {
        if let NodeState::Alive(view) = &state
            && others.contains(view.id())
        {
            found = Some(match view.details() {
                Some(d) => OtherProcess {
                    pid: i64::from(d.process_id().value()),
                    executable: d.executable().to_string(),
                    node: d.name().to_string(),
                },
                None => {
                    OtherProcess { pid: -1, executable: "unknown".into(), node: "unknown".into() }
                }
            });
            return CallbackProgression::Stop;
        }
        CallbackProgression::Continue
    })
    .map_err(|e| ipc_err("listing iceoryx2 nodes", e))?;
    Ok(found)
}

/// Subscribers connected to a service (a publisher's listeners).
pub fn subscribers<T: std::fmt::Debug + ZeroCopySend>(
    service: &PubSubFactory<ipc::Service, T, ()>,
) -> usize {
    service.dynamic_config().number_of_subscribers()
}

/// The service `<prefix>/input`, opened or created (for [`subscribers`]).
pub fn input_service_port(
    node: &Node<ipc::Service>,
    prefix: &str,
) -> Result<PubSubFactory<ipc::Service, InputSample, ()>, LiveError> {
    open_service::<InputSample>(node, &input_service(prefix), INPUT_QOS)
}

/// Sends a copy of `value`.
pub fn send<T: std::fmt::Debug + ZeroCopySend + Copy>(
    publisher: &Publisher<ipc::Service, T, ()>,
    value: T,
) -> Result<(), LiveError> {
    publisher.send_copy(value).map(|_| ()).map_err(|e| ipc_err("sending", e))
}

/// Takes every sample waiting for `subscriber`, oldest first, into `visit`.
pub fn drain<T: std::fmt::Debug + ZeroCopySend + Copy>(
    subscriber: &Subscriber<ipc::Service, T, ()>,
    mut visit: impl FnMut(&T),
) -> Result<usize, LiveError> {
    let mut n = 0;
    while let Some(sample) = subscriber.receive().map_err(|e| ipc_err("receiving", e))? {
        visit(sample.payload());
        n += 1;
    }
    Ok(n)
}

/// The payload type name, size and alignment iceoryx2 records for `<name>` (as another
/// language must match them).
pub fn payload_type<T: std::fmt::Debug + ZeroCopySend>(
    node: &Node<ipc::Service>,
    name: &str,
    qos: Qos,
) -> Result<(String, usize, usize), LiveError> {
    let service = open_service::<T>(node, name, qos)?;
    let d = &service.static_config().message_type_details().payload;
    Ok((d.type_name().to_string(), d.size(), d.alignment()))
}
