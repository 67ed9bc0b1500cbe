#include "campaign/execute.h"

#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>

#include "campaign/report.h"
#include "campaign/worker.h"
#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/progress.h"

namespace ferry::campaign {
namespace fs = std::filesystem;

namespace {

double now_seconds() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// The one-line command that reruns an instance from its kept folder.
std::string repro_command(const Spec& spec, const Instance& instance, const fs::path& kept) {
  return "ferry run " + (kept / "scenario.yaml").string() + " --cycles " + std::to_string(spec.cycles) + (spec.figures ? "" : " --no-figures") +
         " -o out/" + spec.name + "-" + instance.id + "\n";
}

}  // namespace

std::string shard_name(const ExecuteOptions& options) { return std::to_string(options.shard_index) + "/" + std::to_string(options.shard_count); }

int shard_size(const Campaign& campaign, int shard_index, int shard_count) {
  const int first = shard_index - 1;
  return first < campaign.instance_count ? (campaign.instance_count - 1 - first) / shard_count + 1 : 0;
}

PendingInstances::PendingInstances(const CampaignFolder& folder, const Campaign& campaign, const ExecuteOptions& options)
    : folder_(folder), campaign_(campaign), step_(options.shard_count), next_(options.shard_index - 1),
      mine_(shard_size(campaign, options.shard_index, options.shard_count)) {
  for (int index = next_; index < campaign.instance_count; index += step_) skipped_ += folder.finished(index);
  skip_finished();
}

void PendingInstances::skip_finished() {
  while (next_ < campaign_.instance_count && folder_.finished(next_)) next_ += step_;
}

Instance PendingInstances::pop() {
  const int index = next_;
  next_ += step_;
  skip_finished();
  return campaign_.instance(index);
}

InstanceTask prepare_instance(const CampaignFolder& folder, const Spec& spec, const Instance& instance) {
  write_file_atomically(folder.scenario_file(instance), instance.scenario_yaml, Replace::kFileOfOwnedFolder);
  // A process killed after keeping an instance's folder but before recording it left the folder
  // kept: it is Ferry's, and the instance runs again from its working folder.
  std::error_code ignored;
  const fs::path work = folder.work_dir(instance);
  for (bool failed : {true, false}) {
    const fs::path kept = folder.kept_dir(instance, failed);
    if (!fs::exists(kept, ignored)) continue;
    if (!fs::exists(work, ignored)) fs::rename(kept, work, ignored);
    else remove_instance_folder(kept);
  }
  fs::create_directories(work, ignored);
  require_input(fs::is_directory(work, ignored), work.string() + ": cannot create the instance's working folder");
  return {folder.scenario_file(instance), work / "run", spec.cycles, spec.figures};
}

InstanceResult record_instance(CampaignFolder& folder, const Spec& spec, const Instance& instance, InstanceResult result) {
  result.id = instance.id;
  result.index = instance.index;
  result.seed = instance.seed;
  result.values = instance.values;
  result.agents = instance.agents;
  result.objects = instance.objects;
  result.regions = instance.regions;
  const bool failed = result.status != InstanceStatus::kPass;
  const fs::path work = folder.work_dir(instance);
  if (spec.keep == Keep::kSummaries || (!failed && spec.keep == Keep::kFailures)) {
    remove_instance_folder(work);
  } else {
    const fs::path kept = folder.kept_dir(instance, failed);
    write_file_atomically(work / "scenario.yaml", instance.scenario_yaml, Replace::kFileOfOwnedFolder);
    write_file_atomically(work / "repro.txt", repro_command(spec, instance, kept), Replace::kFileOfOwnedFolder);
    std::error_code error;
    fs::rename(work, kept, error);
    require_input(!error, kept.string() + ": cannot keep the instance's folder (" + error.message() + ")");
  }
  folder.append(result);
  return result;
}

CampaignCounts finish_campaign(CampaignFolder& folder, const Campaign& campaign, const ExecuteOptions& options) {
  // The records come back from results.jsonl (the folder keeps none in memory), one copy of them:
  // in index order, an instance listed twice reported by its last line, this shard's only.
  std::vector<InstanceResult> results = folder.results();
  std::stable_sort(results.begin(), results.end(), [](const InstanceResult& a, const InstanceResult& b) { return a.index < b.index; });
  std::size_t kept = 0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const bool superseded = i + 1 < results.size() && results[i + 1].index == results[i].index;
    if (superseded || results[i].index % options.shard_count != options.shard_index - 1) continue;
    if (kept != i) results[kept] = std::move(results[i]);
    ++kept;
  }
  results.resize(kept);
  CampaignCounts counts;
  counts.total = shard_size(campaign, options.shard_index, options.shard_count);
  for (const InstanceResult& r : results) {
    switch (r.status) {
      case InstanceStatus::kPass: ++counts.pass; break;
      case InstanceStatus::kFail: ++counts.fail; break;
      case InstanceStatus::kUnsatisfiable: ++counts.unsatisfiable; break;
      case InstanceStatus::kInvalid: ++counts.invalid; break;
      case InstanceStatus::kError: ++counts.error; break;
    }
  }
  const bool complete = static_cast<int>(results.size()) == counts.total;
  write_reports(folder.root(), campaign, std::move(results), this_environment(options.ferry_version, shard_name(options), options.jobs));
  folder.set_complete(complete);
  malloc_trim(0);  // the records read back are many small blocks that glibc would keep resident
  return counts;
}

CampaignCounts run_local(const Campaign& campaign, const ExecuteOptions& options, const InstanceRunner& runner) {
  require_input(options.jobs >= 1 && options.jobs <= 1024, "-j: must be from 1 to 1024 (got " + std::to_string(options.jobs) + ")");
  CampaignFolder folder(options.output_dir, campaign, shard_name(options), options.force);
  PendingInstances pending(folder, campaign, options);
  {
    Progress progress(pending.mine(), pending.skipped(), options.quiet);
    WorkerPool pool(runner, campaign.spec.limits);
    std::map<int, Instance> running;  // the instances the workers run, by index: at most -j of them
    while (!pending.empty() || pool.running() > 0) {
      while (!pending.empty() && pool.running() < options.jobs) {
        Instance instance = pending.pop();
        const InstanceTask task = prepare_instance(folder, campaign.spec, instance);
        pool.start(instance.index, task, folder.work_dir(instance) / "worker.log");
        running.emplace(instance.index, std::move(instance));
      }
      const auto [index, result] = pool.wait_one();
      const auto it = running.find(index);
      progress.instance_done(record_instance(folder, campaign.spec, it->second, result));
      running.erase(it);
    }
  }
  CampaignCounts counts = finish_campaign(folder, campaign, options);
  counts.skipped = pending.skipped();
  return counts;
}

CampaignCounts merge_folders(const std::vector<fs::path>& folders, const ExecuteOptions& options, std::vector<std::string>& missing) {
  require_input(!folders.empty(), "merge: give the shard folders to merge");
  std::vector<CampaignFolderInfo> infos;
  for (const fs::path& folder : folders) {
    infos.push_back(read_campaign_folder(folder));
    const CampaignFolderInfo& first = infos.front();
    require_input(infos.back().fingerprint == first.fingerprint,
                  folder.string() + ": comes from another spec than " + folders.front().string() + " (fingerprint " +
                      infos.back().fingerprint + ", not " + first.fingerprint + ")");
  }
  const Campaign campaign = load_campaign(infos.front().spec);
  require_input(campaign.fingerprint == infos.front().fingerprint,
                infos.front().spec + ": the spec has changed since the shards ran (fingerprint " + campaign.fingerprint + ", shards " +
                    infos.front().fingerprint + ")");
  std::map<int, std::size_t> source;  // instance index → folder
  for (std::size_t f = 0; f < infos.size(); ++f) {
    for (const InstanceResult& r : infos[f].results) {
      const auto [it, inserted] = source.emplace(r.index, f);
      require_input(inserted || it->second == f, "merge: instance " + r.id + " is in both " + folders[it->second].string() + " and " +
                                                     folders[f].string() + "; merge shards that do not overlap");
    }
  }
  ExecuteOptions whole = options;
  whole.shard_index = whole.shard_count = 1;
  CampaignFolder out(options.output_dir, campaign, shard_name(whole), options.force);
  for (std::size_t f = 0; f < infos.size(); ++f) {
    for (const InstanceResult& r : infos[f].results) {
      if (out.finished(r.index)) continue;
      const Instance instance = campaign.instance(r.index);
      write_file_atomically(out.scenario_file(instance), instance.scenario_yaml, Replace::kFileOfOwnedFolder);
      // The instance's kept folder (a failure, or a pass with keep: everything) comes along.
      for (bool failed : {true, false}) {
        const fs::path from = folders[f] / (failed ? "failures" : "instances") / instance.id;
        std::error_code error;
        if (!fs::exists(from, error) || fs::exists(out.kept_dir(instance, failed), error)) continue;
        fs::copy(from, out.kept_dir(instance, failed), fs::copy_options::recursive, error);
        require_input(!error, from.string() + ": cannot copy into " + out.kept_dir(instance, failed).string() + " (" + error.message() + ")");
        write_file_atomically(out.kept_dir(instance, failed) / "repro.txt", repro_command(campaign.spec, instance, out.kept_dir(instance, failed)), Replace::kFileOfOwnedFolder);
      }
      out.append(r);
    }
  }
  for (int index = 0; index < campaign.instance_count; ++index)
    if (!out.finished(index)) missing.push_back(campaign.instance_id(index));
  return finish_campaign(out, campaign, whole);
}

Progress::Progress(int total, int already_done, bool quiet)
    : total_(total), done_(already_done), started_with_(already_done), quiet_(quiet), terminal_(::isatty(STDERR_FILENO) == 1), start_(now_seconds()) {
  if (!quiet_ && already_done > 0)
    std::cout << "campaign: resuming, " << already_done << " of " << total << " instances already finished" << std::endl;
}

void Progress::instance_done(const InstanceResult& result) {
  ++done_;
  ++(result.status == InstanceStatus::kPass ? pass_ : other_);
  if (quiet_) return;
  const double elapsed = now_seconds() - start_;
  const int ran = done_ - started_with_;
  const double eta = ran > 0 ? elapsed / ran * (total_ - done_) : 0;
  if (terminal_) {
    std::cerr << "\rcampaign: " << done_ << "/" << total_ << " done, " << pass_ << " pass, " << other_ << " not, "
              << eta_text(eta) << "   " << std::flush;
  } else {
    char wall[32];
    std::snprintf(wall, sizeof wall, "%.2f", result.wall.total);
    std::cout << "campaign: [" << done_ << "/" << total_ << "] " << result.id << " " << status_name(result.status) << " (" << wall << " s)"
              << (result.failure.empty() ? "" : ": " + result.failure) << std::endl;
  }
}

Progress::~Progress() {
  if (!quiet_ && terminal_) std::cerr << std::endl;
}

}  // namespace ferry::campaign
