// The LLM scheduler in the browser (and node 18+): fetch() is the transport of the C++ scheduler.
//
//   import { scheduleWithLlm } from './llm_fetch.mjs';
//   module.loadLexicon(bytesOfLexicon);            // for the rule-based fallback (data/lexicon.s2mlex)
//   const r = await scheduleWithLlm(module, {story, url: 'http://127.0.0.1:8080/v1', model: 'llama3'});
//   // r: {ok, schedule: {actions, warnings}, llm, error}
//
// fetch() is asynchronous and the C++ transport is a synchronous callable, so the module exposes the
// scheduler's conversation step by step (Module.LlmConversation: s2m::schedule::llm_conversation, the
// one the native llm_scheduler runs) and this file only moves its requests and replies: the prompt, the
// validation of an answer, the one retry with its error and the rule-based fallback with its warning are
// the C++ code's, so the browser and `s2m schedule --llm` behave the same.
//
// Each request is a POST of JSON to `${url}/chat/completions`, with `Authorization: Bearer ${apiKey}`
// when a key is given, and gives up after timeoutMs (an AbortController, and a timer that does not
// wait for a fetch that ignores it). A timeout, a connection or HTTP error, or a second bad answer ends
// in the rule-based scheduler's schedule, whose first warning says why. scheduleWithLlm never throws;
// ok is false only when no schedule could be made (a bad scene, or the LLM failed and no lexicon is
// loaded). The key goes only into the request's header: never into a schedule, warning or error.

/** The schedule of `story` from an OpenAI-compatible chat-completions endpoint, or the fallback's.
 *  @param module     the s2m_wasm module (createS2M()'s result)
 *  @param story      the story text
 *  @param sceneJson  a scene file's JSON text, or null for the built-in scene
 *  @param url        the API's base URL, e.g. "http://127.0.0.1:8080/v1"
 *  @param model      the model name to ask for
 *  @param apiKey     the bearer token, if the endpoint wants one
 *  @param timeoutMs  per request, like `s2m schedule --llm-timeout` (60 s)
 *  @param fetch      the fetch() to use
 *  @returns {Promise<{ok: boolean, schedule: ?{actions: object[], warnings: string[]}, llm: boolean, error: string}>}
 *           llm: whether the LLM's answer made the schedule (false: the rule-based scheduler's) */
export async function scheduleWithLlm(
  module,
  { story, sceneJson = null, url, model = 'default', apiKey = '', timeoutMs = 60000, fetch = globalThis.fetch } = {},
) {
  const redact = (text) => (apiKey ? String(text).split(String(apiKey)).join('[API key]') : String(text));
  let conversation = null;
  try {
    conversation = new module.LlmConversation(String(story ?? ''), sceneJson ?? null, String(model || 'default'));
    const target = endpointOf(url);
    // The conversation ends by itself (an answer, a failed request, or the second bad answer); the
    // bound only guards this loop.
    for (let i = 0; !conversation.done() && i < 16; i++) {
      const body = conversation.nextRequest();
      const reply = target.error
        ? { status: 0, body: '', error: target.error }
        : await post(fetch, target, body, apiKey, timeoutMs);
      conversation.onReply(reply.status, redact(reply.body), redact(reply.error));
    }
    const r = conversation.result();
    return r.ok
      ? { ok: true, schedule: JSON.parse(redact(r.schedule)), llm: r.llm, error: '' }
      : { ok: false, schedule: null, llm: false, error: redact(r.error) };
  } catch (e) {
    return { ok: false, schedule: null, llm: false, error: redact(`internal error: ${describe(e)}`) };
  } finally {
    try {
      conversation?.delete();
    } catch {
      // already deleted or never made: nothing to free
    }
  }
}

/** `${url}/chat/completions` and the origin that messages may name (never the URL's user or password). */
function endpointOf(url) {
  let u;
  try {
    u = new URL(String(url ?? ''));
  } catch {
    return { error: 'the LLM URL is not a URL' };
  }
  if (u.protocol !== 'http:' && u.protocol !== 'https:') return { error: 'the LLM URL is not an http:// or https:// URL' };
  const base = String(url).replace(/\/+$/, '');
  return { href: `${base}/chat/completions`, origin: u.origin, error: '' };
}

/** One POST; resolves to the C++ http_reply's fields {status, body, error} (status 0: no reply). */
async function post(fetchFn, target, body, apiKey, timeoutMs) {
  if (typeof fetchFn !== 'function') return { status: 0, body: '', error: 'no fetch() here' };
  const ms = Number(timeoutMs) > 0 ? Number(timeoutMs) : 60000;
  const controller = typeof AbortController === 'function' ? new AbortController() : null;
  let timer;
  const timedOut = new Promise((resolve) => {
    timer = setTimeout(() => {
      controller?.abort();
      resolve({ status: 0, body: '', error: `timed out after ${ms / 1000} s (${target.origin})` });
    }, ms);
  });
  const request = (async () => {
    try {
      const headers = { 'Content-Type': 'application/json' };
      if (apiKey) headers.Authorization = `Bearer ${apiKey}`;
      const r = await fetchFn(target.href, { method: 'POST', headers, body, signal: controller?.signal });
      const text = await r.text();
      if (!r.status) return { status: 0, body: '', error: `no readable response from ${target.origin} (cross-origin requests need its CORS headers)` };
      return { status: r.status, body: text, error: '' };
    } catch (e) {
      return { status: 0, body: '', error: `${describe(e)} (${target.origin})` };
    }
  })();
  try {
    return await Promise.race([request, timedOut]);
  } finally {
    clearTimeout(timer);
  }
}

/** An exception's message, with node's cause ("fetch failed: ECONNREFUSED"). */
function describe(e) {
  const message = (e && e.message) || String(e);
  const cause = e && e.cause;
  const detail = cause && (cause.code || cause.message);
  return detail ? `${message}: ${detail}` : message;
}
