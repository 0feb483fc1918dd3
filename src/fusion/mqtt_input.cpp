// The daemons' topics through libmosquitto's own loop thread (mosquitto_loop_start): it only
// stamps and queues each message, so nothing here waits for the fusion.
#include <mosquitto.h>

#include <algorithm>
#include <mutex>
#include <stdexcept>

#include "persontrack/fusion/inputs.h"

namespace persontrack::fusion {
namespace {

void lib_init() {
    static std::once_flag once;
    std::call_once(once, [] { mosquitto_lib_init(); });
}

}  // namespace

MqttInput::MqttInput(const MqttInputOptions& o, LineQueue& q) : o_(o), q_(q) {
    lib_init();
    m_ = mosquitto_new(o_.client_id.empty() ? nullptr : o_.client_id.c_str(), true, this);
    if (!m_) throw std::runtime_error("mqtt: cannot create a client");
    if (!o_.username.empty())
        mosquitto_username_pw_set(m_, o_.username.c_str(), o_.password.c_str());
    mosquitto_reconnect_delay_set(m_, 0.5, 30, true);
    mosquitto_connect_callback_set(m_, &MqttInput::on_connect);
    mosquitto_disconnect_callback_set(
        m_, [](mosquitto*, void* self, int) { static_cast<MqttInput*>(self)->connected_ = false; });
    mosquitto_message_callback_set(m_, [](mosquitto* m, void* self, const mosquitto_message* msg) {
        on_message(m, self, msg);
    });
    // connect_async + loop_start: a broker that is not up yet is retried by the loop.
    mosquitto_connect_async(m_, o_.host.c_str(), o_.port, 10);
    if (mosquitto_loop_start(m_) != MOSQ_ERR_SUCCESS) {
        mosquitto_destroy(m_);
        throw std::runtime_error("mqtt: cannot start the client's thread");
    }
}

MqttInput::~MqttInput() {
    mosquitto_disconnect(m_);
    mosquitto_loop_stop(m_, true);
    mosquitto_destroy(m_);
}

void MqttInput::on_connect(mosquitto* m, void* self, int rc) {
    auto* in = static_cast<MqttInput*>(self);
    if (rc != 0) return;
    in->connected_ = true;
    for (const char* t : {"/tracks", "/version", "/status"})
        mosquitto_subscribe(m, nullptr, (in->o_.filter + t).c_str(), 0);
}

void MqttInput::on_message(mosquitto*, void* self, const void* raw) {
    auto* in = static_cast<MqttInput*>(self);
    const auto* msg = static_cast<const mosquitto_message*>(raw);
    const std::string topic = msg->topic ? msg->topic : "";
    const size_t slash = topic.rfind('/');
    if (slash == std::string::npos) return;
    InLine l;
    l.source = topic.substr(0, slash);
    if (!in->o_.ignore_prefix.empty() && l.source == in->o_.ignore_prefix) return;
    l.topic = topic.substr(slash + 1);
    l.text.assign(static_cast<const char*>(msg->payload), size_t(std::max(0, msg->payloadlen)));
    l.rx_s = steady_now_s();
    in->q_.push(std::move(l));
}

}  // namespace persontrack::fusion
