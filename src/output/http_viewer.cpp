// One live-view WebSocket viewer (http_impl.h): the newest frame, paced to max_fps; a viewer whose
// socket does not drain keeps one frame waiting (replaced by newer ones, each replacement
// counted) and is closed after stall_timeout_s.
#include "http_impl.h"

namespace persontrack::output {

Viewer::Viewer(HttpServer::Impl& server, tcp::socket socket)
    : server_(server), ws_(std::move(socket)), timer_(server.io) {}

void Viewer::start(Request req) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator(
        [](websocket::response_type& res) { res.set(http::field::server, "persontrack"); }));
    ws_.read_message_max(4096);  // the page sends nothing; anything else is small or refused
    auto self = shared_from_this();
    auto held = std::make_shared<Request>(std::move(req));
    ws_.async_accept(*held, [self, held](const beast::error_code& ec) {
        if (ec) {
            ++self->server_.bad_requests;
            self->close();
            return;
        }
        self->open_ = true;
        ++self->server_.viewers_accepted;
        self->server_.viewers.push_back(self);
        self->read_next();
        Frame latest;  // a new viewer sees the newest frame at once
        {
            std::lock_guard<std::mutex> lock(self->server_.mutex);
            latest = self->server_.latest;
        }
        self->offer(latest);
    });
}

// Read-only: every message a viewer sends is discarded (and counted); reading keeps the
// WebSocket's pings and close handshake working.
void Viewer::read_next() {
    auto self = shared_from_this();
    ws_.async_read(incoming_, [self](const beast::error_code& ec, size_t) {
        if (ec) {
            self->close();
            return;
        }
        ++self->server_.messages_ignored;
        self->incoming_.consume(self->incoming_.size());
        self->read_next();
    });
}

void Viewer::hold(Frame& slot, const Frame& f) {
    if (slot) server_.release_bytes(slot->size());
    slot = f;
    if (slot) server_.hold_bytes(slot->size());
}

void Viewer::offer(const Frame& f) {
    if (!open_ || closed_ || !f) return;
    const auto now = Clock::now();
    if (sending_ &&
        now - send_started_ > std::chrono::duration<double>(server_.options.stall_timeout_s)) {
        ++server_.viewers_dropped_slow;  // its socket has not drained for stall_timeout_s
        close();
        return;
    }
    if (waiting_) ++server_.frames_skipped;  // a newer frame replaces the one not yet sent
    hold(waiting_, f);
    send_when_due();
}

void Viewer::send_when_due() {
    if (sending_ || !waiting_ || closed_) return;
    const auto now = Clock::now();
    if (now >= next_due_) {
        Frame f = waiting_;
        hold(waiting_, nullptr);
        send(std::move(f));
        return;
    }
    if (timer_armed_) return;
    timer_armed_ = true;
    timer_.expires_at(next_due_);
    auto self = shared_from_this();
    timer_.async_wait([self](const beast::error_code&) {
        self->timer_armed_ = false;
        self->send_when_due();
    });
}

void Viewer::send(Frame f) {
    const auto now = Clock::now();
    send_started_ = now;
    next_due_ = now + std::chrono::duration_cast<Clock::duration>(
                          std::chrono::duration<double>(1.0 / server_.options.max_fps));
    hold(sending_, f);
    ws_.text(true);
    auto self = shared_from_this();
    ws_.async_write(boost::asio::buffer(*f), [self](const beast::error_code& ec, size_t bytes) {
        self->on_sent(ec, bytes);
    });
}

void Viewer::on_sent(const beast::error_code& ec, size_t bytes) {
    hold(sending_, nullptr);
    if (ec) {
        close();
        return;
    }
    ++server_.frames_sent;
    server_.bytes_sent += bytes;
    send_when_due();
}

void Viewer::close() {
    if (closed_) return;
    closed_ = true;
    --server_.viewer_count;
    hold(waiting_, nullptr);  // a frame on the wire is released when its write ends (aborted)
    timer_.cancel();
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ignored);
    beast::get_lowest_layer(ws_).socket().close(ignored);
}

}  // namespace persontrack::output
