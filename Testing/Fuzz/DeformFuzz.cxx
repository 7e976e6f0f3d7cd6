#include "DeformFuzz.h"

#include "vtkAbstractArray.h"
#include "vtkAlgorithm.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkFieldData.h"
#include "vtkLogger.h"
#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkStringArray.h"
#include "vtkStringOutputWindow.h"
#include "vtkTable.h"
#include "vtkUnstructuredGrid.h"

#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <sstream>

namespace deformfuzz
{
namespace
{
void Mix(std::size_t& h, std::size_t v)
{
  h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
}

void MixDouble(std::size_t& h, double x)
{
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  Mix(h, static_cast<std::size_t>(bits));
}

void HashFields(std::size_t& h, vtkFieldData* fields)
{
  if (!fields)
  {
    return;
  }
  Mix(h, static_cast<std::size_t>(fields->GetNumberOfArrays()));
  for (int a = 0; a < fields->GetNumberOfArrays(); ++a)
  {
    vtkAbstractArray* array = fields->GetAbstractArray(a);
    if (!array)
    {
      continue;
    }
    Mix(h, std::hash<std::string>()(array->GetName() ? array->GetName() : ""));
    Mix(h, static_cast<std::size_t>(array->GetNumberOfValues()));
    if (auto* data = vtkDataArray::SafeDownCast(array))
    {
      for (vtkIdType i = 0; i < data->GetNumberOfValues(); ++i)
      {
        MixDouble(h,
          data->GetComponent(i / data->GetNumberOfComponents(),
            static_cast<int>(i % data->GetNumberOfComponents())));
      }
    }
    else if (auto* strings = vtkStringArray::SafeDownCast(array))
    {
      for (vtkIdType i = 0; i < strings->GetNumberOfValues(); ++i)
      {
        Mix(h, std::hash<std::string>()(strings->GetValue(i)));
      }
    }
  }
}

// Whether the filter wrote only pipeline-level failures, which do not say what to fix.
bool OnlyGenericErrors(const std::string& log)
{
  std::istringstream lines(log);
  std::string line;
  bool any = false;
  bool specific = false;
  while (std::getline(lines, line))
  {
    if (line.find("ERROR") == std::string::npos && line.find("vtk") == std::string::npos)
    {
      continue;
    }
    if (line.find("returned failure for request") != std::string::npos)
    {
      any = true;
    }
    else if (line.find("ERROR") == std::string::npos && line.size() > 20)
    {
      specific = true; // the text lines of an error message
    }
  }
  return any && !specific;
}

// The first array of `output` (point or cell data, all leaves) that is not finite while
// the input's array of that name is (a transformed normal or vector gone NaN), or "".
std::string NonFiniteArray(vtkDataObject* input, vtkDataObject* output)
{
  auto* in = vtkDataSet::SafeDownCast(input);
  auto* out = vtkDataSet::SafeDownCast(output);
  if (!in || !out)
  {
    return std::string();
  }
  auto finite = [](vtkDataArray* a)
  {
    for (vtkIdType i = 0; i < a->GetNumberOfValues(); ++i)
    {
      if (!std::isfinite(a->GetComponent(
            i / a->GetNumberOfComponents(), static_cast<int>(i % a->GetNumberOfComponents()))))
      {
        return false;
      }
    }
    return true;
  };
  for (int cells = 0; cells < 2; ++cells)
  {
    vtkFieldData* o = cells ? static_cast<vtkFieldData*>(out->GetCellData()) : out->GetPointData();
    vtkFieldData* i = cells ? static_cast<vtkFieldData*>(in->GetCellData()) : in->GetPointData();
    for (int a = 0; a < o->GetNumberOfArrays(); ++a)
    {
      vtkDataArray* array = o->GetArray(a);
      if (!array || !array->GetName())
      {
        continue;
      }
      vtkDataArray* source = i->GetArray(array->GetName());
      if ((!source || finite(source)) && !finite(array))
      {
        return std::string(cells ? "cell" : "point") + " array '" + array->GetName() + "'";
      }
    }
  }
  return std::string();
}

// The child: make and run the case, judge it. "" = pass. `outcome`: what the filter did.
std::string Judge(const Case& c, std::string& outcome)
{
  vtkNew<vtkStringOutputWindow> log;
  vtkOutputWindow::SetInstance(log);
  vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF); // the log above has it all
  Run run;
  std::vector<std::size_t> before;
  try
  {
    run = c.Make();
    if (!run.Filter)
    {
      return "the case made no filter (harness error)";
    }
    for (const auto& input : run.Inputs)
    {
      before.push_back(ContentHash(input));
    }
    run.Filter->Update();
  }
  catch (const std::exception& e)
  {
    return std::string("an exception escaped: ") + e.what();
  }
  for (std::size_t k = 0; k < run.Inputs.size(); ++k)
  {
    if (ContentHash(run.Inputs[k]) != before[k])
    {
      return "input " + std::to_string(k) + " was modified";
    }
  }
  const std::string text = log->GetOutput();
  if (std::getenv("DEFORM_FUZZ_CASE"))
  {
    std::printf("%s\n", text.c_str()); // debugging one case: what the filter said
  }
  const bool error = text.find("ERROR") != std::string::npos;
  vtkDataObject* output = run.Filter->GetOutputDataObject(0);
  const long long outPoints = NumberOfPoints(output);
  const long long inPoints = run.Inputs.empty() ? 0 : NumberOfPoints(run.Inputs[0]);
  auto firstLines = [&text]()
  {
    std::string t = text.substr(0, 600);
    for (char& ch : t)
    {
      ch = ch == '\n' ? ' ' : ch;
    }
    return t;
  };
  outcome = error ? "refused" : "valid";
  if (error)
  {
    if (run.Expectation == Expect::Success)
    {
      return "refused a valid input: " + firstLines();
    }
    if (outPoints > 0)
    {
      return "an error, yet an output of " + std::to_string(outPoints) + " points: " + firstLines();
    }
    if (OnlyGenericErrors(text))
    {
      return "an error that does not say what is wrong: " + firstLines();
    }
    return "";
  }
  if (run.Expectation == Expect::Error)
  {
    return "accepted an input that must be refused (" + std::to_string(outPoints) + " points out" +
      (text.empty() ? "" : "; said: " + firstLines()) + ")";
  }
  if (!PointsFinite(output))
  {
    return "a success with non-finite output points" + (text.empty() ? "" : ": " + firstLines());
  }
  const std::string badArray =
    run.Inputs.empty() ? std::string() : NonFiniteArray(run.Inputs[0], output);
  if (!badArray.empty())
  {
    return "a success with non-finite values in its " + badArray;
  }
  if (run.KeepsPoints && outPoints != inPoints)
  {
    return "a success with " + std::to_string(outPoints) + " output points for " +
      std::to_string(inPoints) + " input points";
  }
  if (!run.KeepsPoints && inPoints > 0 && outPoints == 0)
  {
    return "an empty output without an error";
  }
  if (run.Check)
  {
    const std::string wrong = run.Check(output);
    if (!wrong.empty())
    {
      return wrong;
    }
  }
  return "";
}
} // namespace

std::size_t ContentHash(vtkDataObject* object)
{
  std::size_t h = 0;
  if (!object)
  {
    return h;
  }
  Mix(h, std::hash<std::string>()(object->GetClassName()));
  if (auto* composite = vtkCompositeDataSet::SafeDownCast(object))
  {
    vtkSmartPointer<vtkCompositeDataIterator> it =
      vtkSmartPointer<vtkCompositeDataIterator>::Take(composite->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      Mix(h, it->GetCurrentFlatIndex());
      Mix(h, ContentHash(it->GetCurrentDataObject()));
    }
    return h;
  }
  if (auto* set = vtkPointSet::SafeDownCast(object))
  {
    for (vtkIdType i = 0; i < set->GetNumberOfPoints(); ++i)
    {
      double x[3];
      set->GetPoint(i, x);
      MixDouble(h, x[0]);
      MixDouble(h, x[1]);
      MixDouble(h, x[2]);
    }
  }
  if (auto* data = vtkDataSet::SafeDownCast(object))
  {
    Mix(h, static_cast<std::size_t>(data->GetNumberOfCells()));
    HashFields(h, data->GetPointData());
    HashFields(h, data->GetCellData());
  }
  if (auto* poly = vtkPolyData::SafeDownCast(object))
  {
    for (vtkCellArray* cells :
      { poly->GetVerts(), poly->GetLines(), poly->GetPolys(), poly->GetStrips() })
    {
      Mix(h, static_cast<std::size_t>(cells ? cells->GetNumberOfConnectivityIds() : 0));
    }
  }
  if (auto* table = vtkTable::SafeDownCast(object))
  {
    HashFields(h, table->GetRowData());
  }
  HashFields(h, object->GetFieldData());
  return h;
}

long long NumberOfPoints(vtkDataObject* object)
{
  if (auto* composite = vtkCompositeDataSet::SafeDownCast(object))
  {
    long long n = 0;
    vtkSmartPointer<vtkCompositeDataIterator> it =
      vtkSmartPointer<vtkCompositeDataIterator>::Take(composite->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      n += NumberOfPoints(it->GetCurrentDataObject());
    }
    return n;
  }
  auto* data = vtkDataSet::SafeDownCast(object);
  return data ? static_cast<long long>(data->GetNumberOfPoints()) : 0;
}

bool PointsFinite(vtkDataObject* object)
{
  if (auto* composite = vtkCompositeDataSet::SafeDownCast(object))
  {
    vtkSmartPointer<vtkCompositeDataIterator> it =
      vtkSmartPointer<vtkCompositeDataIterator>::Take(composite->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      if (!PointsFinite(it->GetCurrentDataObject()))
      {
        return false;
      }
    }
    return true;
  }
  auto* data = vtkDataSet::SafeDownCast(object);
  for (vtkIdType i = 0; data && i < data->GetNumberOfPoints(); ++i)
  {
    double x[3];
    data->GetPoint(i, x);
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
    {
      return false;
    }
  }
  return true;
}

std::vector<std::string> RunCases(const std::vector<Case>& cases, double limit)
{
  std::vector<std::string> failures;
  // DEFORM_FUZZ_CASE=text: only the cases whose name contains it, in this process (no fork,
  // no limits), for a debugger.
  const char* only = std::getenv("DEFORM_FUZZ_CASE");
  for (const Case& c : cases)
  {
    if (only)
    {
      if (c.Name.find(only) != std::string::npos)
      {
        std::string outcome;
        const std::string verdict = Judge(c, outcome);
        std::printf("%s %s: %s\n", outcome.c_str(), c.Name.c_str(), verdict.c_str());
        if (!verdict.empty())
        {
          failures.push_back(c.Name + ": " + verdict);
        }
      }
      continue;
    }
    int channel[2];
    if (pipe(channel) != 0)
    {
      failures.push_back(c.Name + ": the harness could not make a pipe");
      continue;
    }
    std::fflush(nullptr);
    const pid_t child = fork();
    if (child == 0)
    {
      close(channel[0]);
#if !defined(__SANITIZE_ADDRESS__)
      // A case that allocates without limit meets this cap instead of the machine's.
      rlimit cap{ 4ULL << 30, 4ULL << 30 };
      setrlimit(RLIMIT_AS, &cap);
#endif
      std::string verdict;
      std::string outcome = "-";
      try
      {
        verdict = Judge(c, outcome);
      }
      catch (const std::exception& e)
      {
        verdict = std::string("an exception escaped: ") + e.what();
      }
      catch (...)
      {
        verdict = "an unknown exception escaped";
      }
      verdict = "done:" + outcome + "|" + verdict;
      ssize_t written = write(channel[1], verdict.data(), verdict.size());
      (void)written;
      close(channel[1]);
      _exit(0);
    }
    close(channel[1]);
    if (child < 0)
    {
      close(channel[0]);
      failures.push_back(c.Name + ": the harness could not fork");
      continue;
    }
    // Read the verdict until the child closes the pipe, or the time is up.
    std::string verdict;
    const auto start = std::chrono::steady_clock::now();
    bool timedOut = false;
    for (;;)
    {
      const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (elapsed > limit)
      {
        timedOut = true;
        break;
      }
      pollfd p{ channel[0], POLLIN, 0 };
      const int ready = poll(&p, 1, 100);
      if (ready > 0)
      {
        char buffer[4096];
        const ssize_t got = read(channel[0], buffer, sizeof buffer);
        if (got <= 0)
        {
          break; // closed: the child finished or died
        }
        verdict.append(buffer, static_cast<std::size_t>(got));
      }
    }
    close(channel[0]);
    if (timedOut)
    {
      kill(child, SIGKILL);
    }
    int status = 0;
    waitpid(child, &status, 0);
    const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::string failure;
    if (timedOut)
    {
      failure = "a hang: still running after " + std::to_string(static_cast<int>(limit)) + " s";
    }
    else if (WIFSIGNALED(status))
    {
      failure = std::string("a crash: ") + strsignal(WTERMSIG(status));
    }
    else if (verdict.rfind("done:", 0) != 0)
    {
      failure = "a crash: the process exited (" + std::to_string(WEXITSTATUS(status)) +
        ") without a verdict";
    }
    std::string outcome = "-";
    if (!timedOut && !WIFSIGNALED(status) && verdict.rfind("done:", 0) == 0)
    {
      const std::size_t bar = verdict.find('|');
      outcome = verdict.substr(5, bar - 5);
      failure = verdict.substr(bar + 1);
    }
    std::printf("%-5s %-8s %6.2f s  %s%s%s\n", failure.empty() ? "ok" : "FAIL", outcome.c_str(),
      seconds, c.Name.c_str(), failure.empty() ? "" : ": ", failure.c_str());
    std::fflush(stdout);
    if (!failure.empty())
    {
      failures.push_back(c.Name + ": " + failure);
    }
  }
  return failures;
}
}
