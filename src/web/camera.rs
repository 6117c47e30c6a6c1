//! The head camera of a live run in the Rapier world, for Foxglove: the view is rendered by
//! ray casts on a worker thread from a snapshot of the world's colliders
//! ([`sim_rapier::CameraSnapshot`]), never in the 5 ms tick, and published as
//! `foxglove.RawImage` with its `foxglove.CameraCalibration` on the topics of the run logs.
//! A snapshot offered while the worker still renders the previous one is dropped (counted):
//! the image rate falls, the tick never waits.

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{SyncSender, TrySendError, sync_channel};
use std::thread::JoinHandle;

use controller::CameraImage;
use runlog::{CameraCalibrationMsg, RawImageMsg, Time, nanos, schema, topics};
use sim_rapier::{CameraSettings, CameraSnapshot, Image};

use super::server::publish;
use super::{LiveServer, WebError};

/// The worker.
pub struct CameraWorker {
    tx: Option<SyncSender<CameraSnapshot>>,
    thread: Option<JoinHandle<()>>,
    /// Images published and snapshots dropped (the worker was busy).
    counts: Arc<(AtomicU64, AtomicU64)>,
}

impl CameraWorker {
    /// Starts the worker: images of `settings` size and optics, in the optical frame `frame`,
    /// on `server`.
    pub fn start(
        server: &LiveServer,
        settings: CameraSettings,
        frame: String,
    ) -> Result<CameraWorker, WebError> {
        let image_channel =
            server.channel(topics::CAMERA_IMAGE, schema::names::RAW_IMAGE, schema::raw_image())?;
        let calibration_channel = server.channel(
            topics::CAMERA_CALIBRATION,
            schema::names::CAMERA_CALIBRATION,
            schema::camera_calibration(),
        )?;
        // One waiting snapshot at most: the newest view matters, not a backlog.
        let (tx, rx) = sync_channel::<CameraSnapshot>(1);
        let counts = Arc::new((AtomicU64::new(0), AtomicU64::new(0)));
        let published = counts.clone();
        let thread = std::thread::Builder::new()
            .name("headsteer-camera".into())
            .spawn(move || {
                let mut image = Image::new();
                let mut buf = Vec::new();
                let mut cam = CameraImage {
                    time: 0.0,
                    frame,
                    width: settings.width,
                    height: settings.height,
                    k: settings.k(),
                    rgb: Vec::new(),
                };
                for snapshot in rx {
                    if snapshot.render(&settings, &mut image).is_err() {
                        continue;
                    }
                    cam.time = snapshot.time();
                    cam.rgb.clear();
                    cam.rgb.extend_from_slice(&image.rgb);
                    let t = nanos(cam.time);
                    let ts = Time::from_nanos(t);
                    publish(&image_channel, &mut buf, &RawImageMsg::of(&cam, ts), t);
                    publish(&calibration_channel, &mut buf, &CameraCalibrationMsg::of(&cam, ts), t);
                    published.0.fetch_add(1, Ordering::Relaxed);
                }
            })
            .map_err(|e| WebError::Channel(format!("camera thread: {e}")))?;
        Ok(CameraWorker { tx: Some(tx), thread: Some(thread), counts })
    }

    /// Hands a snapshot over (never waits; dropped while the previous one renders).
    pub fn offer(&self, snapshot: CameraSnapshot) {
        if let Some(tx) = &self.tx
            && let Err(TrySendError::Full(_)) = tx.try_send(snapshot)
        {
            self.counts.1.fetch_add(1, Ordering::Relaxed);
        }
    }

    /// Images published so far, and snapshots dropped.
    pub fn counts(&self) -> (u64, u64) {
        (self.counts.0.load(Ordering::Relaxed), self.counts.1.load(Ordering::Relaxed))
    }
}

impl Drop for CameraWorker {
    fn drop(&mut self) {
        drop(self.tx.take());
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}
