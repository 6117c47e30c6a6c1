// A small client of the Foxglove WebSocket protocol, subprotocol foxglove.sdk.v1 (the SDK's
// src/protocol/v1 and common/): JSON text ops, little-endian binary frames.

export const SUBPROTOCOL = 'foxglove.sdk.v1';

// Server binary opcodes.
export const OP_MESSAGE_DATA = 0x01;
export const OP_TIME = 0x02;
// Client binary opcode.
export const OP_CLIENT_MESSAGE_DATA = 0x01;

const utf8 = new TextEncoder();
const fromUtf8 = new TextDecoder();

// One server binary frame (ArrayBuffer or typed array) as
// {op: 'messageData', subscriptionId, logTimeNs, payload: Uint8Array} | {op: 'time', timeNs} | null.
// Times are Numbers (exact below 2^53 ns, 104 days of sim time).
export function parseBinary(data) {
  const bytes = data instanceof Uint8Array ? data : new Uint8Array(data);
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  if (bytes.length < 1) return null;
  const op = bytes[0];
  if (op === OP_MESSAGE_DATA && bytes.length >= 13) {
    return {
      op: 'messageData',
      subscriptionId: view.getUint32(1, true),
      logTimeNs: Number(view.getBigUint64(5, true)),
      payload: bytes.subarray(13),
    };
  }
  if (op === OP_TIME && bytes.length >= 9) {
    return { op: 'time', timeNs: Number(view.getBigUint64(1, true)) };
  }
  return null;
}

// A client message-data frame: opcode, u32 LE channel id, payload (object -> JSON, or bytes).
export function encodeClientMessage(channelId, payload) {
  const body = payload instanceof Uint8Array ? payload : utf8.encode(JSON.stringify(payload));
  const out = new Uint8Array(5 + body.length);
  out[0] = OP_CLIENT_MESSAGE_DATA;
  new DataView(out.buffer).setUint32(1, channelId, true);
  out.set(body, 5);
  return out;
}

export function decodeJson(payload) {
  return JSON.parse(fromUtf8.decode(payload));
}

// Connects, keeps the subscriptions and client channels across reconnects (backoff 0.5 s
// doubling to 8 s). Listeners: onChange(client) on any connection change, onServerStatus(msg)
// for the server's status ops, onTime(ns) for time frames. `state`: offline | connecting | open.
export class FoxgloveClient {
  constructor(url, { WebSocketImpl = globalThis.WebSocket } = {}) {
    this.url = url;
    this.WebSocketImpl = WebSocketImpl;
    this.handlers = new Map(); // topic -> [callback(msg, logTimeNs, topic)]
    this.clientChannels = new Map(); // topic -> {id, topic, encoding, schemaName}
    this.onChange = () => {};
    this.onServerStatus = () => {};
    this.onTime = () => {};
    this.backoffMs = 500;
    this.closed = false;
    this.nextClientChannelId = 1;
    this.state = 'offline';
    this.offlineText = 'offline';
    this.reset();
  }

  reset() {
    this.ws = null;
    this.open = false;
    this.serverInfo = null;
    this.channels = new Map(); // id -> advertised channel
    this.subscriptions = new Map(); // subscription id -> channel
    this.subscribedChannels = new Map(); // channel id -> subscription id
    this.advertisedIds = new Set(); // client channel ids advertised on this socket
    this.nextSubscriptionId = 1;
  }

  connect() {
    this.closed = false;
    this.reset();
    this.state = 'connecting';
    this.onChange(this);
    let ws;
    try {
      ws = new this.WebSocketImpl(this.url, [SUBPROTOCOL]);
    } catch (e) {
      this.scheduleReconnect(String(e));
      return;
    }
    ws.binaryType = 'arraybuffer';
    this.ws = ws;
    ws.onopen = () => {
      this.open = true;
      this.state = 'open';
      if (ws.protocol && ws.protocol !== SUBPROTOCOL) console.warn('server chose subprotocol', ws.protocol);
      this.onChange(this);
    };
    ws.onmessage = (ev) => this.handleMessage(ev.data);
    // Browsers fire close after error; some clients fire only error: handle whichever comes first.
    const lost = (why) => {
      if (this.ws !== ws) return;
      this.reset();
      try { ws.close(); } catch { /* already closed */ }
      if (!this.closed) this.scheduleReconnect(why);
    };
    ws.onclose = () => lost('closed');
    ws.onerror = () => lost('error');
  }

  scheduleReconnect(reason) {
    const delay = this.backoffMs;
    this.backoffMs = Math.min(this.backoffMs * 2, 8000);
    this.state = 'offline';
    this.offlineText = `offline (${reason}), retrying in ${(delay / 1000).toFixed(1)} s`;
    this.onChange(this);
    clearTimeout(this.timer);
    this.timer = setTimeout(() => this.connect(), delay);
  }

  close() {
    this.closed = true;
    clearTimeout(this.timer);
    if (this.ws) this.ws.close();
    this.reset();
    this.state = 'offline';
    this.offlineText = 'closed';
    this.onChange(this);
  }

  send(obj) {
    if (this.ws && this.open) this.ws.send(JSON.stringify(obj));
  }

  handleMessage(data) {
    if (typeof data === 'string') {
      let msg;
      try { msg = JSON.parse(data); } catch { return; }
      this.handleJson(msg);
      return;
    }
    const frame = parseBinary(data);
    if (!frame) return;
    if (frame.op === 'time') {
      this.onTime(frame.timeNs);
      return;
    }
    const channel = this.subscriptions.get(frame.subscriptionId);
    if (!channel || channel.encoding !== 'json') return;
    const callbacks = this.handlers.get(channel.topic);
    if (!callbacks) return;
    let msg;
    try { msg = decodeJson(frame.payload); } catch (e) { console.warn('bad JSON on', channel.topic, e); return; }
    for (const cb of callbacks) cb(msg, frame.logTimeNs, channel.topic);
  }

  handleJson(msg) {
    switch (msg.op) {
      case 'serverInfo':
        this.serverInfo = msg;
        this.backoffMs = 500;
        this.advertiseClientChannels();
        break;
      case 'advertise':
        for (const ch of msg.channels || []) this.channels.set(ch.id, ch);
        this.subscribeWanted();
        break;
      case 'unadvertise':
        for (const id of msg.channelIds || []) {
          const sub = this.subscribedChannels.get(id);
          if (sub !== undefined) this.subscriptions.delete(sub);
          this.subscribedChannels.delete(id);
          this.channels.delete(id);
        }
        break;
      case 'status':
        this.onServerStatus(msg);
        break;
      default:
        break;
    }
    this.onChange(this);
  }

  // Calls callback(msg, logTimeNs, topic) for each message of `topic` (now and after reconnects).
  subscribe(topic, callback) {
    if (!this.handlers.has(topic)) this.handlers.set(topic, []);
    this.handlers.get(topic).push(callback);
    this.subscribeWanted();
  }

  subscribeWanted() {
    const subs = [];
    for (const ch of this.channels.values()) {
      if (!this.handlers.has(ch.topic) || this.subscribedChannels.has(ch.id)) continue;
      const id = this.nextSubscriptionId++;
      this.subscriptions.set(id, ch);
      this.subscribedChannels.set(ch.id, id);
      subs.push({ id, channelId: ch.id });
    }
    if (subs.length) this.send({ op: 'subscribe', subscriptions: subs });
  }

  isSubscribed(topic) {
    for (const ch of this.subscriptions.values()) if (ch.topic === topic) return true;
    return false;
  }

  // A client channel; advertised now (if the server allows clientPublish) and after reconnects.
  advertise(topic, schemaName, encoding = 'json') {
    if (!this.clientChannels.has(topic)) {
      this.clientChannels.set(topic, { id: this.nextClientChannelId++, topic, encoding, schemaName });
    }
    if (this.serverInfo) this.advertiseClientChannels();
  }

  advertiseClientChannels() {
    const caps = (this.serverInfo && this.serverInfo.capabilities) || [];
    if (!caps.includes('clientPublish')) return;
    const fresh = [...this.clientChannels.values()].filter((c) => !this.advertisedIds.has(c.id));
    if (!fresh.length) return;
    this.send({ op: 'advertise', channels: fresh });
    for (const c of fresh) this.advertisedIds.add(c.id);
  }

  canPublish(topic) {
    const ch = this.clientChannels.get(topic);
    return this.open && !!ch && this.advertisedIds.has(ch.id);
  }

  // Sends obj on a client channel; false when not connected (nothing is queued).
  publish(topic, obj) {
    if (!this.canPublish(topic)) return false;
    // A socket that cannot keep up would deliver stale commands: drop instead.
    if (this.ws.bufferedAmount > 16384) return false;
    this.ws.send(encodeClientMessage(this.clientChannels.get(topic).id, obj));
    return true;
  }
}
