// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// HeadeyeTest SCRIPT.json CLI.csv [MODEL.json]: the C# binding
// (bindings/csharp/Headeye.cs) run under Mono against libheadeye_c. Checks
// the Frame layout against the C struct's, that bad input throws with the
// field first, then evaluates SCRIPT (with MODEL, or the built-in model) in
// chunks and compares every frame with CLI.csv, the CLI's frames for the
// same script (`headeye script SCRIPT --local --format csv`), to 1e-9
// degrees. Prints what it compared; exits 1 on the first difference.

using System;
using System.Globalization;
using System.IO;
using System.Runtime.InteropServices;

public static class HeadeyeTest
{
    const double kTolerance = 1e-9;

    static int Fail(string what)
    {
        Console.Error.WriteLine("HeadeyeTest: " + what);
        return 1;
    }

    static string Layout()
    {
        string[] fields = { "time_s", "eye_phase", "head_pitch_deg", "target_index",
                            "left_eye_yaw_deg", "upper_lid_deg" };
        int[] offsets = { 8, 40, 48, 80, 88, 144 };
        int size = Marshal.SizeOf(typeof(Headeye.Frame));
        if (size != Headeye.Frame.NativeSize) return "sizeof(Frame) " + size;
        for (int i = 0; i < fields.Length; ++i)
        {
            int at = Marshal.OffsetOf(typeof(Headeye.Frame), fields[i]).ToInt32();
            if (at != offsets[i]) return fields[i] + " at " + at + ", C has " + offsets[i];
        }
        return null;
    }

    // The message of what `action` throws, or null if it does not throw.
    static string Thrown(Action action)
    {
        try { action(); } catch (Headeye.HeadeyeException e) { return e.Message; }
        return null;
    }

    static string BadInput(Headeye.Clip clip)
    {
        string m = Thrown(() => Headeye.Clip.FromJson(
            "{\"fps\": 60, \"targets\": [{\"yaw_deg\": 100}]}"));
        if (m == null || !m.StartsWith("targets[0].yaw_deg must be"))
            return "out-of-range yaw: " + (m ?? "no error");
        m = Thrown(() => Headeye.Clip.FromJson("{\"fps\": 60,"));
        if (m == null || !m.StartsWith("script_json: not JSON: "))
            return "bad JSON: " + (m ?? "no error");
        m = Thrown(() => clip.Evaluate(clip.FrameCount - 1, new Headeye.Frame[2]));
        if (m == null || !m.StartsWith("count: ")) return "past the end: " + (m ?? "no error");
        m = Thrown(() => clip.Evaluate(0, uint.MaxValue));
        if (m == null || !m.StartsWith("count: ")) return "huge count: " + (m ?? "no error");
        return null;
    }

    static int Phase(string name, string[] names)
    {
        int i = Array.IndexOf(names, name);
        return i < 0 ? -1 : i + 1;  // headeye.v1 numbers: UNSPECIFIED is 0.
    }

    static int Main(string[] args)
    {
        if (args.Length < 2) return Fail("usage: HeadeyeTest SCRIPT.json CLI.csv [MODEL.json]");
        string layout = Layout();
        if (layout != null) return Fail("Frame layout differs from headeye_frame: " + layout);

        string model = args.Length > 2 ? File.ReadAllText(args[2]) : null;
        using (var clip = Headeye.Clip.FromJson(File.ReadAllText(args[0]), model))
        {
            string bad = BadInput(clip);
            if (bad != null) return Fail(bad);

            string[] lines = File.ReadAllLines(args[1]);
            string[] header = lines[0].Split(',');
            // Every frame field is compared: the CLI wrote them all.
            foreach (string field in new[] { "left_eye_yaw_deg", "right_eye_pitch_deg", "target_yaw_deg",
                                             "fixation_distance_m", "upper_lid_deg" })
                if (Array.IndexOf(header, field) < 0) return Fail(args[1] + " has no column " + field);
            uint n = clip.FrameCount;
            if (lines.Length - 1 != n)
                return Fail("the clip has " + n + " frames, the CLI " + (lines.Length - 1));

            // Chunks of 37 from the middle to the end, then the start.
            var frames = new Headeye.Frame[n];
            var chunk = new Headeye.Frame[37];
            uint start = n / 2;
            for (uint first = 0; first < n; first += (uint)chunk.Length)
            {
                uint at = (start + first) % n;
                uint count = Math.Min((uint)chunk.Length, n - at);
                var part = count == chunk.Length ? chunk : new Headeye.Frame[count];
                clip.Evaluate(at, part);
                Array.Copy(part, 0, frames, at, count);
                if (count < chunk.Length) first -= (uint)chunk.Length - count;
            }

            string[] eye = { "LATENCY", "SACCADE", "VOR", "FIXATION" };
            string[] head = { "LATENCY", "MOVEMENT", "HOLD" };
            double worst = 0;
            int exact = 0, compared = 0;
            for (uint i = 0; i < n; ++i)
            {
                string[] row = lines[i + 1].Split(',');
                Headeye.Frame f = frames[i];
                for (int c = 0; c < header.Length; ++c)
                {
                    string name = header[c];
                    if (name == "eye_phase" || name == "head_phase")
                    {
                        int want = name == "eye_phase" ? Phase(row[c], eye) : Phase(row[c], head);
                        int got = name == "eye_phase" ? f.eye_phase : f.head_phase;
                        if (got != want) return Fail("frame " + i + " " + name + " " + got + " != " + row[c]);
                        continue;
                    }
                    object boxed = typeof(Headeye.Frame).GetField(name).GetValue(f);
                    double got_value = Convert.ToDouble(boxed, CultureInfo.InvariantCulture);
                    double want_value = double.Parse(row[c], CultureInfo.InvariantCulture);
                    double d = Math.Abs(got_value - want_value);
                    worst = Math.Max(worst, d);
                    ++compared;
                    if (d == 0) ++exact;
                    if (!(d <= kTolerance))
                        return Fail("frame " + i + " " + name + " " + got_value.ToString("R") +
                                    " != CLI " + row[c]);
                }
            }
            Console.WriteLine("HeadeyeTest: " + n + " frames, " + compared + " values equal the CLI's to " +
                              kTolerance + " (" + exact + " exactly; worst " + worst + ")");
        }
        return 0;
    }
}
