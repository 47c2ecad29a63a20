// SessionCluster: a batch's messages between the ranks, told apart by their session prefix.
#include "hsuco/study/session.hpp"

#include <chrono>
#include <sstream>
#include <thread>

#include <fmt/format.h>

namespace hsuco {

SessionCluster::SessionCluster(Cluster& real, std::size_t session)
    : real_(real), prefix_(fmt::format("S{}|", session)) {}

void SessionCluster::send(int dest, Tag tag, const std::string& data) {
    real_.send(dest, tag, real_.rank() == 0 ? data : prefix_ + data);
}

bool SessionCluster::poll(int& source, Tag& tag, std::string& data) {
    while (real_.poll(source, tag, data)) {
        if (real_.rank() != 0) {
            if (tag == Tag::Note && data == "end") {
                tag = Tag::Stop;
            }
            return true;
        }
        if (data.size() < 2 || data[0] != 'S' || data.find('|') == std::string::npos) {
            return true;  // from outside any batch (a rank that failed to start)
        }
        if (data.compare(0, prefix_.size(), prefix_) == 0) {
            data.erase(0, prefix_.size());
            return true;
        }
    }
    return false;
}

void noteRanks(Cluster& cluster, const std::string& text) {
    for (int r = 1; r < cluster.size(); ++r) {
        cluster.send(r, Tag::Note, text);
    }
}

void serveSessions(Cluster& cluster, const std::string& start, const SessionBatch& batch) {
    const std::string head = start + " ";
    for (;;) {
        int source = 0;
        Tag tag = Tag::Stop;
        std::string data;
        if (!cluster.poll(source, tag, data)) {
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
            continue;
        }
        if (tag == Tag::Stop || (tag == Tag::Note && data == "done")) {
            return;
        }
        if (tag != Tag::Note || data.rfind(head, 0) != 0) {
            continue;  // late traffic of a batch that ended
        }
        std::istringstream in(data.substr(head.size()));
        std::size_t session = 0;
        in >> session;
        SessionCluster sc(cluster, session);
        batch(session, in, sc);
    }
}

}  // namespace hsuco
