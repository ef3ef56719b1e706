// Issue 14, modelled: the expected efficiency of synchronous data-parallel training on N = 2
// to 64 nodes (src/distributed/scaling_model.h), for both networks of the paper's system,
// from the parameter counts of our DepthNet and ConfidenceNet and the step time measured by
// experiments/scaling/measure.sh.
//
//   scaling_model --measured results/scaling/measured.json --out results/scaling
//   -> model.csv (every configuration) and model.md (the tables and their reading)
//
// flags -> validate -> count -> model -> report.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "src/distributed/scaling_model.h"
#include "src/io/integer_list.h"
#include "src/io/json_reader.h"
#include "src/io/stereo_pair.h"
#include "src/nn/confidence_net.h"
#include "src/nn/depth_net.h"
#include "src/training/training_options.h"

DEFINE_string(measured, "results/scaling/measured.json", "experiments/scaling/measure.sh's output.");
DEFINE_string(out, "results/scaling", "Output folder.");
DEFINE_double(latency_us, 10.0, "Per-message latency of the network, microseconds (~10 for MPI over TCP/Ethernet).");
DEFINE_double(backward_fraction, 2.0 / 3.0,
              "Share of a step's compute in the backward (2/3: a convolution's backward costs twice its forward "
              "in MACs, data and weights).");
DEFINE_double(bucket_mb, 4.0, "Gradient bucket size, MB (train's --mpi_bucket_mb).");
DEFINE_string(speedups, "1,10,100", "Nodes to model, as compute speed-ups over the measured one (1 = this node).");

namespace zdepth {
namespace {

struct NetCase {
  std::string name;      // e.g. "paper 512x256"
  double parameters;     // DepthNet + ConfidenceNet
  double step_s;         // compute time of one batch-4 step on the measured node
};

double MacsPerImage(NetworkSize size, int h, int w) {
  nn::DepthNet<float> d(DepthConfigFor(size));
  return d.MacsPerImage(h, w);  // ConfidenceNet's share scales the same way between sizes
}

double Parameters(NetworkSize size) {
  nn::DepthNet<float> d(DepthConfigFor(size));
  nn::ConfidenceNet<float> c(ConfidenceConfigFor(size));
  return static_cast<double>(d.parameter_count() + c.parameter_count());
}

int Main(int argc, char** argv) {
  if (argc > 1) throw InputError(std::string("unexpected argument '") + argv[1] + "'");
  if (!(FLAGS_latency_us >= 0) || !(FLAGS_backward_fraction > 0 && FLAGS_backward_fraction < 1) ||
      !(FLAGS_bucket_mb > 0))
    throw InputError("need --latency_us >= 0, 0 < --backward_fraction < 1, --bucket_mb > 0");
  const std::vector<int> speedups = ParseIntegerList(FLAGS_speedups, "--speedups");
  const JsonDocument m = ReadJsonFile(FLAGS_measured);
  const double measured_step = m.RequireNumber("one_process_two_threads.step_s");
  const std::string net_name = m.RequireString("net");
  const nlohmann::json* cpu = m.Find("cpu");
  const std::string cpu_name = cpu != nullptr && cpu->is_string() ? cpu->get<std::string>() : std::string("?");
  NetworkSize measured_net;
  if (!ParseNetworkSize(net_name, &measured_net))
    throw InputError("'" + FLAGS_measured + "': net '" + net_name + "' is not paper, half, quarter or tiny");
  if (!(measured_step > 0))
    throw InputError("'" + FLAGS_measured + "': one_process_two_threads.step_s must be > 0");
  const double base_macs = MacsPerImage(measured_net, 128, 256);
  const std::vector<NetCase> cases = {
      {NetworkSizeName(measured_net) + " 256x128 (measured)", Parameters(measured_net), measured_step},
      {"paper 512x256", Parameters(NetworkSize::kPaper),
       measured_step * MacsPerImage(NetworkSize::kPaper, 256, 512) / base_macs}};
  const std::vector<double> links = {10, 25, 100};
  const std::vector<int> ranks = {2, 4, 8, 16, 32, 64};
  const double latency = FLAGS_latency_us * 1e-6;

  std::filesystem::create_directories(FLAGS_out);
  std::ofstream csv(FLAGS_out + "/model.csv");
  csv << "net,parameters,node_speedup,compute_s,gbit_per_s,ranks,bytes_per_rank,allreduce_s,buckets,"
         "efficiency_no_overlap,efficiency_overlap\n";
  std::ostringstream md;
  md << "# Modelled: data-parallel efficiency on N nodes\n\n"
     << "Made by `build/experiments/scaling_model --measured " << FLAGS_measured << "` (latency "
     << FLAGS_latency_us << " us per message, backward " << FLAGS_backward_fraction << " of a step, buckets of "
     << FLAGS_bucket_mb << " MB) from the step time measured on " << cpu_name
     << " (`measured.md`). Model: src/distributed/scaling_model.h. Each node trains a batch of 4 with both "
        "networks and Adam; the global batch is 4 N.\n\n"
     << "- **Bytes per step and rank** (ring allreduce): 2 (N - 1) / N x 4 B x P, P = DepthNet + ConfidenceNet "
        "parameters.\n"
     << "- **Allreduce time**: 2 (N - 1) messages of latency a, plus the bytes over the link.\n"
     << "- **Efficiency** t_c / (t_c + exposed): without overlap every allreduce second is exposed; with the "
        "buckets started during the backward, communication up to the backward's length hides, except the last "
        "bucket's share. The speed-up over one node is N x efficiency.\n\n";
  for (const NetCase& c : cases) {
    const int buckets = std::max(1, static_cast<int>(std::ceil(c.parameters * 4.0 / (FLAGS_bucket_mb * 1048576.0))));
    char line[512];
    std::snprintf(line, sizeof line, "## %s: P = %.2f M parameters (%.1f MB of gradients, %d buckets)\n\n",
                  c.name.c_str(), c.parameters / 1e6, c.parameters * 4 / 1048576.0, buckets);
    md << line;
    for (int speedup : speedups) {
      const double compute = c.step_s / speedup;
      std::snprintf(line, sizeof line,
                    "### %s: compute %.3f s per step\n\n| N | MB per rank | allreduce ms at 10 / 25 / 100 Gb/s | "
                    "efficiency no overlap 10 / 25 / 100 | with overlap 10 / 25 / 100 |\n|---:|---:|---:|---:|---:|\n",
                    speedup == 1 ? "this node" : (std::to_string(speedup) + "x faster node").c_str(), compute);
      md << line;
      for (int n : ranks) {
        std::string ms, no, yes;
        for (double gbps : links) {
          const double t = dist::AllreduceSeconds(c.parameters, n, gbps, latency);
          const double e0 = dist::Efficiency(compute, dist::ExposedSeconds(t, compute, FLAGS_backward_fraction, buckets, false));
          const double e1 = dist::Efficiency(compute, dist::ExposedSeconds(t, compute, FLAGS_backward_fraction, buckets, true));
          char cell[64];
          std::snprintf(cell, sizeof cell, "%s%.1f", ms.empty() ? "" : " / ", t * 1e3);
          ms += cell;
          std::snprintf(cell, sizeof cell, "%s%.0f %%", no.empty() ? "" : " / ", 100 * e0);
          no += cell;
          std::snprintf(cell, sizeof cell, "%s%.0f %%", yes.empty() ? "" : " / ", 100 * e1);
          yes += cell;
          csv << '"' << c.name << "\"," << c.parameters << "," << speedup << "," << compute << "," << gbps << "," << n
              << "," << dist::RingAllreduceBytes(c.parameters, n) << "," << t << "," << buckets << "," << e0 << ","
              << e1 << "\n";
        }
        std::snprintf(line, sizeof line, "| %d | %.1f | %s | %s | %s |\n", n,
                      dist::RingAllreduceBytes(c.parameters, n) / 1048576.0, ms.c_str(), no.c_str(), yes.c_str());
        md << line;
      }
      md << "\n";
    }
  }
  md << "## Reading\n\n"
     << "- On CPU nodes like this one a step takes seconds, so even 10 Gb/s keeps the job compute-bound: the "
        "gradients of both networks cross the link in a fraction of the step and the backward hides most of it.\n"
     << "- The faster the node, the larger the exposed share: at 100x (a GPU) the allreduce of the paper net is "
        "comparable to the step, overlap matters, and 10 Gb/s Ethernet is the limit; 100 Gb/s (InfiniBand, RoCE) "
        "restores the efficiency.\n"
     << "- On a GPU cluster the allreduce would run on NCCL instead of MPI: ring and tree algorithms over NVLink "
        "within a node and GPUDirect RDMA between nodes, with the gradients never leaving GPU memory; the bucketed "
        "overlap stays the same (it is what PyTorch's DistributedDataParallel does over NCCL).\n"
     << "- Not modelled: stragglers and load imbalance (synchronous steps wait for the slowest rank; "
        "`measured.md` shows this on one machine), the losses' tiny allreduce (latency only), and data loading, "
        "which each rank does from shared storage.\n";
  std::ofstream(FLAGS_out + "/model.md") << md.str();
  std::printf("scaling_model: wrote %s/model.md and model.csv\n", FLAGS_out.c_str());
  return 0;
}

}  // namespace
}  // namespace zdepth

int main(int argc, char** argv) {
  gflags::SetUsageMessage("Models data-parallel efficiency on N nodes from a measured step time.");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  try {
    return zdepth::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scaling_model: error: %s\n", e.what());
  }
  return 1;
}
