//! The live server of a run: the Foxglove SDK's WebSocket server on its own runtime, its
//! channels (the log's topics and `/sim/parameters`), the parameter handler that checks
//! each request at once, and the listener that sends the once-only messages to late
//! subscribers. Requests reach the simulation thread through a queue (see the parent
//! module).

use super::{
    factor_param, parameters_schema, LiveArgs, MAX_FACTOR, PARAMETERS_SCHEMA, REALTIME_FACTOR,
    TOPIC_PARAMETERS,
};
use anyhow::{anyhow, Context as _};
use foxglove::websocket::{
    AnyClient, Capability, ChannelView, Client, GetParametersResponder, Parameter,
    ParameterHandler, ParameterValue, ServerListener, SetParametersResponder,
};
use foxglove::{Context, PartialMetadata, RawChannel, Schema, WebSocketServer};
use ridecontrol::log::{
    hull_scene_json, topic_schemas, LogOptions, RunInfo, SceneGeometry, TOPIC_VIZ_HULL,
};
use ridecontrol::scenario::tunable::TunableSet;
use std::collections::BTreeMap;
use std::io::Write as _;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc, Mutex};

/// What a client asked, in arrival order, for the simulation thread.
#[derive(Debug)]
pub(super) enum Request {
    /// A validated value of a tunable parameter.
    Set {
        name: String,
        value: f64,
        client: u32,
    },
    /// A new realtime factor (`inf` for 0).
    Factor { value: f64, client: u32 },
    /// A refused request (recorded on `/log`).
    Refused { text: String, client: u32 },
}

/// A message kept for late subscribers: its channel, text and time \[ns\].
pub(super) type Latched = (Arc<RawChannel>, Vec<u8>, u64);

/// State shared by the request handler (server threads) and the simulation thread.
pub(super) struct Shared {
    /// The values accepted so far (what a `get` returns and the next `set` is checked
    /// against).
    tunables: Mutex<TunableSet>,
    factor: Mutex<f64>,
    tx: Mutex<mpsc::Sender<Request>>,
    /// Set after a request was queued; the simulation drains the queue when it sees it.
    pub(super) pending: AtomicBool,
    /// `/viz/hull` and its channel, for late subscribers.
    hull: Mutex<Option<(Arc<RawChannel>, Vec<u8>)>>,
    /// The last `/sim/parameters` message and its channel, for late subscribers.
    pub(super) last_params: Mutex<Option<Latched>>,
}

impl Shared {
    fn send(&self, r: Request) {
        if let Ok(tx) = self.tx.lock() {
            let _ = tx.send(r);
        }
        self.pending.store(true, Ordering::Release);
    }

    fn current(&self, names: &[String]) -> Vec<Parameter> {
        let t = self.tunables.lock().expect("parameter state");
        let f = *self.factor.lock().expect("parameter state");
        let mut all: Vec<Parameter> = t
            .values()
            .into_iter()
            .map(|(n, v)| Parameter::float64(n, v))
            .collect();
        all.push(Parameter::float64(REALTIME_FACTOR, factor_param(f)));
        if names.is_empty() {
            all
        } else {
            all.into_iter()
                .filter(|p| names.contains(&p.name))
                .collect()
        }
    }
}

/// The parameter handler of the live server (see the module docs).
struct Handler(Arc<Shared>);

fn number(v: &Option<ParameterValue>) -> Option<f64> {
    match v {
        Some(ParameterValue::Float64(x)) => Some(*x),
        Some(ParameterValue::Integer(i)) => Some(*i as f64),
        _ => None,
    }
}

impl ParameterHandler for Handler {
    fn get(
        &self,
        _client: AnyClient,
        names: Vec<String>,
        _request_id: Option<String>,
        responder: GetParametersResponder,
    ) {
        responder.respond(self.0.current(&names));
    }

    fn set(
        &self,
        client: AnyClient,
        parameters: Vec<Parameter>,
        _request_id: Option<String>,
        responder: SetParametersResponder,
    ) {
        let id = u32::from(client.id());
        let mut answer = Vec::new();
        for p in parameters {
            let value = number(&p.value);
            let outcome: Result<f64, String> = if p.name == REALTIME_FACTOR {
                match value {
                    Some(0.0) => Ok(f64::INFINITY),
                    Some(v) if v.is_finite() && v > 0.0 && v <= MAX_FACTOR => Ok(v),
                    _ => Err(format!(
                        "expected a number in (0, {MAX_FACTOR:e}], or 0 for as fast as possible"
                    )),
                }
                .inspect(|&f| {
                    *self.0.factor.lock().expect("parameter state") = f;
                    self.0.send(Request::Factor {
                        value: f,
                        client: id,
                    });
                })
            } else {
                match value {
                    None => Err(format!(
                        "expected a number, got {}",
                        p.value
                            .as_ref()
                            .map_or("nothing".to_string(), |v| format!("{v:?}"))
                    )),
                    Some(v) => {
                        let mut t = self.0.tunables.lock().expect("parameter state");
                        match t.with(&p.name, v) {
                            Ok(next) => {
                                *t = next;
                                drop(t);
                                self.0.send(Request::Set {
                                    name: p.name.clone(),
                                    value: v,
                                    client: id,
                                });
                                Ok(v)
                            }
                            Err(e) => Err(e.to_string()),
                        }
                    }
                }
            };
            match outcome {
                Ok(v) => answer.push(Parameter::float64(&p.name, factor_param(v))),
                Err(reason) => {
                    let shown = value.map_or_else(|| format!("{:?}", p.value), |v| format!("{v}"));
                    let text = format!("`{}` = {shown} refused: {reason}", p.name);
                    client.send_warning(text.clone());
                    self.0.send(Request::Refused { text, client: id });
                    // Answer with the value in force (nothing for an unknown name).
                    answer.extend(self.0.current(std::slice::from_ref(&p.name)));
                }
            }
        }
        responder.respond(answer);
    }
}

/// Re-sends the once-only messages to a client that subscribes after they went out.
struct Listener(Arc<Shared>);

impl ServerListener for Listener {
    fn on_subscribe(&self, client: Client, channel: ChannelView) {
        let sink = client.sink_id();
        if channel.topic() == TOPIC_VIZ_HULL {
            if let Some((ch, bytes)) = &*self.0.hull.lock().expect("hull") {
                ch.log_with_meta_to_sink(bytes, PartialMetadata::with_log_time(0u64), sink);
            }
        } else if channel.topic() == TOPIC_PARAMETERS {
            if let Some((ch, bytes, t)) = &*self.0.last_params.lock().expect("parameters") {
                ch.log_with_meta_to_sink(bytes, PartialMetadata::with_log_time(*t), sink);
            }
        }
    }
}

/// The live server of one run.
pub struct LiveServer {
    runtime: tokio::runtime::Runtime,
    /// The SDK context the channels and the server belong to (they hold it weakly).
    _ctx: Arc<Context>,
    pub(super) server: Option<foxglove::WebSocketServerHandle>,
    pub(super) shared: Arc<Shared>,
    pub(super) rx: mpsc::Receiver<Request>,
    /// Channels by topic (the log's, then `/sim/parameters`).
    pub(super) channels: BTreeMap<&'static str, Arc<RawChannel>>,
    pub(super) factor: f64,
}

impl LiveServer {
    /// Start the server for a run described by `info` (its topics from `options`), print its
    /// address on stdout (flushed) and return it.
    pub fn start(
        args: &LiveArgs,
        info: &RunInfo,
        scene: &SceneGeometry,
        options: &LogOptions,
        tunables: TunableSet,
    ) -> anyhow::Result<Self> {
        let runtime = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(2)
            .thread_name("live-server")
            .enable_all()
            .build()
            .context("cannot start the live server's runtime")?;
        let ctx = Context::new();
        let mut channels = BTreeMap::new();
        for t in topic_schemas(info, options) {
            let ch = ctx
                .channel_builder(t.topic)
                .message_encoding("json")
                .schema(Schema::new(t.schema_name, "jsonschema", t.schema))
                .build_raw()
                .map_err(|e| anyhow!("live channel `{}`: {e}", t.topic))?;
            channels.insert(t.topic, ch);
        }
        let names: Vec<String> = tunables.params().iter().map(|p| p.name.clone()).collect();
        let schema = serde_json::to_vec(&parameters_schema(&names)).expect("schema serialises");
        let ch = ctx
            .channel_builder(TOPIC_PARAMETERS)
            .message_encoding("json")
            .schema(Schema::new(PARAMETERS_SCHEMA, "jsonschema", schema))
            .build_raw()
            .map_err(|e| anyhow!("live channel `{TOPIC_PARAMETERS}`: {e}"))?;
        channels.insert(TOPIC_PARAMETERS, ch);
        let (tx, rx) = mpsc::channel();
        let hull = channels
            .get(TOPIC_VIZ_HULL)
            .map(|ch| (ch.clone(), hull_scene_json(scene)));
        let shared = Arc::new(Shared {
            tunables: Mutex::new(tunables),
            factor: Mutex::new(args.realtime_factor),
            tx: Mutex::new(tx),
            pending: AtomicBool::new(false),
            hull: Mutex::new(hull),
            last_params: Mutex::new(None),
        });
        let server = runtime
            .block_on(
                WebSocketServer::new()
                    .name(format!("ridecontrol {}", info.scenario_name))
                    .bind(args.bind.clone(), args.port)
                    .context(&ctx)
                    .capabilities([Capability::Time])
                    .parameter_handler(Arc::new(Handler(shared.clone())))
                    .listener(Arc::new(Listener(shared.clone())))
                    .start(),
            )
            .map_err(|e| {
                anyhow!(
                    "cannot start the live server on {}:{}: {e}",
                    args.bind,
                    args.port
                )
            })?;
        let address = format!("ws://{}:{}", args.bind, server.port());
        println!("live: {address} (open it in Foxglove: Open connection > Foxglove WebSocket)");
        let _ = std::io::stdout().flush();
        Ok(Self {
            runtime,
            _ctx: ctx,
            server: Some(server),
            shared,
            rx,
            channels,
            factor: args.realtime_factor,
        })
    }

    pub(super) fn publish(&self, topic: &str, t_ns: u64, bytes: &[u8]) {
        if let Some(ch) = self.channels.get(topic) {
            ch.log_with_meta(bytes, PartialMetadata::with_log_time(t_ns));
        }
    }

    /// Stop the server (clients are closed).
    pub fn stop(&mut self) {
        if let Some(s) = self.server.take() {
            s.stop().wait_blocking();
        }
    }
}

impl Drop for LiveServer {
    fn drop(&mut self) {
        self.stop();
        // The runtime goes with it (its threads are joined without waiting for the server).
        let _ = &self.runtime;
    }
}
