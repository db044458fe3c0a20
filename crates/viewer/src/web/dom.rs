//! The few things the viewer does to the page itself: its canvas, its messages, downloads, the file picker,
//! the address bar and the clipboard (web-sys, no framework).

use wasm_bindgen::JsCast;
use wasm_bindgen::closure::Closure;

/// The id of the canvas in `index.html` the viewer draws in.
pub const CANVAS_ID: &str = "mecanum-canvas";

/// What the page refused: the message for the status line.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct DomError(pub String);

fn document() -> Option<web_sys::Document> {
    web_sys::window()?.document()
}

/// Milliseconds since the page started loading (`performance.now()`).
pub fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or(0.0, |p| p.now())
}

/// The page's canvas for the viewer, if `index.html` has it.
pub fn canvas() -> Option<web_sys::HtmlCanvasElement> {
    document()?.get_element_by_id(CANVAS_ID)?.dyn_into().ok()
}

/// Shows `text` in the loading notice, or (`None`) hides it.
pub fn set_loading(text: Option<&str>) {
    let Some(element) = document().and_then(|d| d.get_element_by_id("loading")) else {
        return;
    };
    match text {
        Some(text) => {
            element.set_text_content(Some(text));
            let _ = element.class_list().remove_1("hidden");
        }
        None => {
            let _ = element.class_list().add_1("hidden");
        }
    }
}

/// Adds a message to the page's message list (`#messages`): `fatal` ones cover the canvas.
pub fn add_message(text: &str, fatal: bool) {
    let Some(document) = document() else {
        return;
    };
    let Some(list) = document.get_element_by_id("messages") else {
        return;
    };
    let Ok(item) = document.create_element("div") else {
        return;
    };
    item.set_class_name(if fatal { "message fatal" } else { "message" });
    item.set_attribute("role", "alert").ok();
    // As text, never as HTML: a message can quote what a link carried.
    let Ok(span) = document.create_element("span") else {
        return;
    };
    span.set_class_name("text");
    span.set_text_content(Some(text));
    let _ = item.append_child(&span);
    if !fatal && let Ok(close) = document.create_element("button") {
        close.set_text_content(Some("×"));
        close.set_attribute("aria-label", "dismiss").ok();
        close
            .set_attribute("onclick", "this.parentElement.remove()")
            .ok();
        let _ = item.prepend_with_node_1(&close);
    }
    let _ = list.append_child(&item);
    let _ = list.class_list().remove_1("hidden");
}

/// Offers `bytes` as a download named `name`.
///
/// # Errors
/// The page refused to make the file (a message for the status line).
pub fn download(name: &str, mime: &str, bytes: &[u8]) -> Result<(), DomError> {
    let fail = |what: &str| DomError(format!("cannot download {name}: {what}"));
    let document = document().ok_or_else(|| fail("no document"))?;
    let array = js_sys::Uint8Array::from(bytes);
    let parts = js_sys::Array::of1(&array);
    let options = web_sys::BlobPropertyBag::new();
    options.set_type(mime);
    let blob = web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &options)
        .map_err(|_| fail("the browser refused the file"))?;
    let url =
        web_sys::Url::create_object_url_with_blob(&blob).map_err(|_| fail("no object URL"))?;
    let anchor: web_sys::HtmlAnchorElement = document
        .create_element("a")
        .map_err(|_| fail("no link element"))?
        .dyn_into()
        .map_err(|_| fail("no link element"))?;
    anchor.set_href(&url);
    anchor.set_download(name);
    anchor.click();
    // The click has started the download; the URL is not needed after it.
    let _ = web_sys::Url::revoke_object_url(&url);
    Ok(())
}

/// Shows the browser's file picker for `accept`; `done` gets the picked file's name and text (or why not).
///
/// # Errors
/// The page could not make the picker.
pub fn pick_text_file(
    accept: &str,
    done: impl FnOnce(Result<(String, String), DomError>) + 'static,
) -> Result<(), DomError> {
    // As `File.text()` reads it: UTF-8, anything else replaced.
    pick_file(accept, move |picked| {
        done(picked.map(|(name, bytes)| (name, String::from_utf8_lossy(&bytes).into_owned())))
    })
}

/// Shows the browser's file picker for `accept`; `done` gets the picked file's name and bytes (or why not).
///
/// # Errors
/// The page could not make the picker.
pub fn pick_file(
    accept: &str,
    done: impl FnOnce(Result<(String, Vec<u8>), DomError>) + 'static,
) -> Result<(), DomError> {
    let fail = |what: &str| DomError(what.to_string());
    let document = document().ok_or_else(|| fail("no document for the file picker"))?;
    let input: web_sys::HtmlInputElement = document
        .create_element("input")
        .map_err(|_| fail("cannot make a file picker"))?
        .dyn_into()
        .map_err(|_| fail("cannot make a file picker"))?;
    input.set_type("file");
    input.set_accept(accept);
    let picked = input.clone();
    let mut done = Some(done);
    let on_change = Closure::<dyn FnMut()>::new(move || {
        let Some(done) = done.take() else {
            return;
        };
        let Some(file) = picked.files().and_then(|files| files.get(0)) else {
            return;
        };
        let name = file.name();
        let bytes = file.array_buffer();
        wasm_bindgen_futures::spawn_local(async move {
            let read = wasm_bindgen_futures::JsFuture::from(bytes).await;
            done(match read {
                Ok(buffer) => Ok((name, js_sys::Uint8Array::new(&buffer).to_vec())),
                Err(_) => Err(DomError(format!("cannot read {name}"))),
            });
        });
    });
    input.set_onchange(Some(on_change.as_ref().unchecked_ref()));
    // The picker lives until the page goes; one small closure per pick.
    on_change.forget();
    input.click();
    Ok(())
}

/// The bytes at `url` (relative to the page, or any URL the browser may fetch), at most `limit_bytes`.
///
/// # Errors
/// The fetch failed (the network, or a refused cross-origin request), the server did not answer 200, or the
/// answer is larger than `limit_bytes`; each says which URL.
pub async fn fetch_bytes(url: &str, limit_bytes: u32) -> Result<Vec<u8>, DomError> {
    let fail = |why: String| DomError(format!("cannot fetch {url}: {why}"));
    let window = web_sys::window().ok_or_else(|| fail("no window".into()))?;
    let answer = wasm_bindgen_futures::JsFuture::from(window.fetch_with_str(url))
        .await
        .map_err(|_| {
            fail("the request failed (offline, or a server that does not allow this page to read it)".into())
        })?;
    let response: web_sys::Response = answer.dyn_into().map_err(|_| fail("no response".into()))?;
    if !response.ok() {
        return Err(fail(format!(
            "the server answered {} {}",
            response.status(),
            response.status_text()
        )));
    }
    let body = response
        .array_buffer()
        .map_err(|_| fail("no body".into()))?;
    let buffer = wasm_bindgen_futures::JsFuture::from(body)
        .await
        .map_err(|_| fail("the download stopped".into()))?;
    let bytes = js_sys::Uint8Array::new(&buffer);
    if bytes.length() > limit_bytes {
        return Err(fail(format!(
            "{} bytes, more than the {limit_bytes} the page reads",
            bytes.length()
        )));
    }
    Ok(bytes.to_vec())
}

/// Puts this page with `query` into the address bar and on the clipboard; the link.
///
/// # Errors
/// The page has no location.
pub fn share_link(query: &str) -> Result<String, DomError> {
    let fail = |what: &str| DomError(what.to_string());
    let window = web_sys::window().ok_or_else(|| fail("no window for the link"))?;
    let location = window.location();
    let base = format!(
        "{}{}",
        location
            .origin()
            .map_err(|_| fail("no origin for the link"))?,
        location
            .pathname()
            .map_err(|_| fail("no path for the link"))?
    );
    let url = format!("{base}?{query}");
    if let Ok(history) = window.history() {
        let _ = history.replace_state_with_url(&wasm_bindgen::JsValue::NULL, "", Some(&url));
    }
    // The clipboard may be refused (an insecure origin); the address bar and the status line have it too.
    let _ = window.navigator().clipboard().write_text(&url);
    Ok(url)
}
