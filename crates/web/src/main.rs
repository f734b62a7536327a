//! The eframe shell: starts [`tracksim_web::TracksimApp`] in a desktop window or on the web page's
//! canvas. The only file with `cfg(target_arch = "wasm32")` branches besides the small
//! platform and hook modules.

#[cfg(not(target_arch = "wasm32"))]
fn main() -> eframe::Result {
    env_logger::init();
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("tracksim")
            .with_inner_size([1280.0, 800.0])
            .with_min_inner_size([360.0, 480.0]),
        ..Default::default()
    };
    eframe::run_native(
        "tracksim",
        options,
        Box::new(|cc| Ok(Box::new(tracksim_web::TracksimApp::new(cc)))),
    )
}

#[cfg(target_arch = "wasm32")]
fn main() {
    use eframe::wasm_bindgen::JsCast as _;

    eframe::WebLogger::init(log::LevelFilter::Info).ok();
    let web_options = eframe::WebOptions::default();
    wasm_bindgen_futures::spawn_local(async {
        let document = web_sys::window()
            .expect("no window")
            .document()
            .expect("no document");
        let canvas = document
            .get_element_by_id("the_canvas_id")
            .expect("no element with id the_canvas_id")
            .dyn_into::<web_sys::HtmlCanvasElement>()
            .expect("the_canvas_id is not a canvas");
        let start = eframe::WebRunner::new()
            .start(
                canvas,
                web_options,
                Box::new(|cc| {
                    let app = tracksim_web::TracksimApp::new(cc);
                    tracksim_web::hook::install(app.session.clone(), cc.egui_ctx.clone());
                    Ok(Box::new(app))
                }),
            )
            .await;
        if let Some(loading) = document.get_element_by_id("loading_text") {
            match start {
                Ok(()) => loading.remove(),
                Err(e) => {
                    // one line on the page saying why (no panic: the page stays as it is)
                    let text = tracksim_web::platform::start_failure(&format!("{e:?}"));
                    log::error!("failed to start eframe: {e:?}");
                    loading.set_text_content(Some(&text));
                }
            }
        }
    });
}
