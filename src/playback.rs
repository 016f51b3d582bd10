//! Live playback with cpal (feature `playback`): `mimic play CONFIG` runs the config, then plays
//! the teacher's and the learner's audio on the default output device.

use crate::error::{MimicError, Result};
use cpal::traits::{DeviceTrait, HostTrait, StreamTrait};
use std::sync::{Arc, Mutex};

fn fail(message: String) -> MimicError {
    MimicError::Flag {
        flag: "play",
        message,
    }
}

/// Play mono `samples` recorded at `rate` Hz on the default output device, blocking until done.
///
/// # Errors
/// No output device, or a device that refuses the stream (named in the message).
pub fn play(samples: &[f32], rate: u32) -> Result<()> {
    let host = cpal::default_host();
    let device = host.default_output_device().ok_or_else(|| {
        fail(
            "no audio output device found (is a sound card or PulseAudio/ALSA device available?)"
                .into(),
        )
    })?;
    let config = device.default_output_config().map_err(|e| {
        fail(format!(
            "the output device has no usable configuration: {e}"
        ))
    })?;
    let channels = config.channels() as usize;
    let out_rate = config.sample_rate() as f64;
    // Resample by linear interpolation to the device's rate.
    let step = rate as f64 / out_rate;
    let data: Arc<Vec<f32>> = Arc::new(samples.to_vec());
    let position = Arc::new(Mutex::new(0.0f64));
    let (data_cb, pos_cb) = (Arc::clone(&data), Arc::clone(&position));
    let stream = device
        .build_output_stream(
            config.into(),
            move |out: &mut [f32], _: &cpal::OutputCallbackInfo| {
                let mut pos = pos_cb.lock().map(|p| *p).unwrap_or(f64::MAX);
                for frame in out.chunks_mut(channels) {
                    let i = pos as usize;
                    let v = if i + 1 < data_cb.len() {
                        let f = (pos - i as f64) as f32;
                        data_cb[i] * (1.0 - f) + data_cb[i + 1] * f
                    } else {
                        0.0
                    };
                    frame.iter_mut().for_each(|s| *s = v);
                    pos += step;
                }
                if let Ok(mut p) = pos_cb.lock() {
                    *p = pos;
                }
            },
            |e| crate::console::warn(&format!("audio stream error: {e}")),
            None,
        )
        .map_err(|e| fail(format!("cannot open an f32 output stream: {e}")))?;
    stream
        .play()
        .map_err(|e| fail(format!("cannot start playback: {e}")))?;
    let seconds = samples.len() as f64 / rate as f64;
    std::thread::sleep(std::time::Duration::from_secs_f64(seconds + 0.3));
    Ok(())
}
