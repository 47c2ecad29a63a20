// One batch's traffic between the ranks inside the engine's protocol, for commands that run
// repeated batches (optimize: one per evaluation; ride-limit: one per round of its searches).
#pragma once

#include <cstddef>
#include <functional>
#include <istream>
#include <string>

#include "hsuco/study/cluster.hpp"

namespace hsuco {

/// Rank 0 starts a batch with a Note to each rank (its own text, e.g. "eval E X...") and ends
/// it with a Note "end" (endSession; the worker's wrapper hands that to the engine as Stop); a
/// worker's messages carry "S<session>|", so that rank 0 drops late ones of an earlier batch.
class SessionCluster final : public Cluster {
  public:
    SessionCluster(Cluster& real, std::size_t session);
    int rank() const override { return real_.rank(); }
    int size() const override { return real_.size(); }
    void send(int dest, Tag tag, const std::string& data) override;
    bool poll(int& source, Tag& tag, std::string& data) override;
    void finish() override {}

  private:
    Cluster& real_;
    std::string prefix_;
};

/// Rank 0: the Note `text` to every other rank (a batch's start, "end", "done").
void noteRanks(Cluster& cluster, const std::string& text);

/// One batch on a worker rank: its session number, the rest of the start Note's text, and
/// the session's communicator (for executePoints).
using SessionBatch = std::function<void(std::size_t session, std::istream& rest, Cluster& batch)>;

/// A worker rank: runs a batch for every Note "<start> <session> ..." until rank 0 sends
/// "done" (or Stop); other traffic between batches (late messages of one that ended) is dropped.
void serveSessions(Cluster& cluster, const std::string& start, const SessionBatch& batch);

}  // namespace hsuco
