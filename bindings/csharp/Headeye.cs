// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye for C#: P/Invoke over the C API (headeye/c/headeye.h) in
// libheadeye_c. Usable as is in Unity (put this file anywhere under Assets/
// and libheadeye_c with its libraries under Assets/Plugins; see
// docs/integration.md, "Unity") and in any .NET or Mono program that can
// load the library ("headeye_c" resolves to libheadeye_c.so on Linux,
// libheadeye_c.dylib on macOS, headeye_c.dll on Windows).
//
//   using (var clip = Headeye.Clip.FromJson(scriptJson))
//   {
//       Headeye.Frame[] frames = clip.Evaluate(0, clip.FrameCount);
//       float yaw = (float)frames[i].head_yaw_deg;
//   }
//
// Errors are Headeye.HeadeyeException, whose message is the C API's, field
// path first ("targets[0].yaw_deg must be ..."). Plain C# 7.3 (Unity's
// level): no unsafe code, no newer runtime APIs.

using System;
using System.Runtime.InteropServices;
using System.Text;

namespace Headeye
{
    /// <summary>headeye.v1.EyePhase: never Unspecified in a frame.</summary>
    public enum EyePhase
    {
        Unspecified = 0,
        Latency = 1,
        Saccade = 2,
        Vor = 3,
        Fixation = 4,
    }

    /// <summary>headeye.v1.HeadPhase: never Unspecified in a frame.</summary>
    public enum HeadPhase
    {
        Unspecified = 0,
        Latency = 1,
        Movement = 2,
        Hold = 3,
    }

    /// <summary>
    /// One frame, field for field the C API's headeye_frame (and
    /// headeye.v1.HeadEyeFrame): the same names and units. Degrees, yaw +
    /// to the character's left, pitch + up; head relative to the body, eye
    /// relative to the head. Each eye's angles (eye_yaw_deg and
    /// eye_pitch_deg are their means; they differ for near points), the
    /// current target's direction from the eye midpoint and its distance
    /// (0 = at infinity), and upper_lid_deg, the lids' gaze-following lift
    /// (0 unless the script's life.lids_follow_gaze).
    /// </summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct Frame
    {
        public uint index;
        public double time_s;
        public double head_yaw_deg;
        public double eye_yaw_deg;
        public double gaze_yaw_deg;
        public int eye_phase;
        public int head_phase;
        public double head_pitch_deg;
        public double eye_pitch_deg;
        public double gaze_pitch_deg;
        public double eyelid_closure;
        public uint target_index;
        public double left_eye_yaw_deg;
        public double right_eye_yaw_deg;
        public double left_eye_pitch_deg;
        public double right_eye_pitch_deg;
        public double target_yaw_deg;
        public double target_pitch_deg;
        public double fixation_distance_m;
        public double upper_lid_deg;

        public EyePhase EyePhase { get { return (EyePhase)eye_phase; } }
        public HeadPhase HeadPhase { get { return (HeadPhase)head_phase; } }

        /// <summary>The size of headeye_frame in C, bytes.</summary>
        public const int NativeSize = 152;
    }

    /// <summary>A failed headeye call; Message says why, field first.</summary>
    public class HeadeyeException : Exception
    {
        public HeadeyeException(string message) : base(message) { }
    }

    /// <summary>The C functions, as headeye/c/headeye.h declares them.</summary>
    public static class Native
    {
        public const string Library = "headeye_c";

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl)]
        public static extern IntPtr headeye_clip_from_json(byte[] script_json, byte[] model_json);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl)]
        public static extern IntPtr headeye_last_error();

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl)]
        public static extern uint headeye_clip_frame_count(ClipHandle clip);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl)]
        public static extern int headeye_clip_evaluate(ClipHandle clip, uint first, uint count,
                                                       [Out] Frame[] frames);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl)]
        public static extern void headeye_clip_free(IntPtr clip);

        /// <summary>`s` as NUL-terminated UTF-8, null for null.</summary>
        public static byte[] Utf8(string s)
        {
            if (s == null) return null;
            byte[] text = Encoding.UTF8.GetBytes(s);
            byte[] z = new byte[text.Length + 1];
            Buffer.BlockCopy(text, 0, z, 0, text.Length);
            return z;
        }

        /// <summary>This thread's last error, "" if none.</summary>
        public static string LastError()
        {
            IntPtr p = headeye_last_error();
            if (p == IntPtr.Zero) return "";
            int n = 0;
            while (Marshal.ReadByte(p, n) != 0) ++n;
            byte[] bytes = new byte[n];
            Marshal.Copy(p, bytes, 0, n);
            return Encoding.UTF8.GetString(bytes);
        }
    }

    /// <summary>Owns a headeye_clip*; frees it once, even if not disposed.</summary>
    public sealed class ClipHandle : SafeHandle
    {
        public ClipHandle() : base(IntPtr.Zero, true) { }

        public override bool IsInvalid { get { return handle == IntPtr.Zero; } }

        internal static ClipHandle Wrap(IntPtr clip)
        {
            var h = new ClipHandle();
            h.SetHandle(clip);
            return h;
        }

        protected override bool ReleaseHandle()
        {
            Native.headeye_clip_free(handle);
            return true;
        }
    }

    /// <summary>
    /// A planned gaze script: made once, then evaluated by frame index, each
    /// frame a pure function of its index (any chunking, any order, any
    /// thread gives the same values).
    /// </summary>
    public sealed class Clip : IDisposable
    {
        private readonly ClipHandle handle_;

        private Clip(ClipHandle handle) { handle_ = handle; }

        /// <summary>
        /// A clip from a headeye.v1.GazeScript in proto3 JSON, planned with
        /// the model in modelJson (a headeye.v1.ModelFile in proto3 JSON,
        /// e.g. models/paper.json) or, when null, the built-in model.
        /// Throws HeadeyeException naming the field at fault.
        /// </summary>
        public static Clip FromJson(string scriptJson, string modelJson = null)
        {
            if (scriptJson == null) throw new ArgumentNullException("scriptJson");
            IntPtr clip = Native.headeye_clip_from_json(Native.Utf8(scriptJson),
                                                        Native.Utf8(modelJson));
            if (clip == IntPtr.Zero) throw new HeadeyeException(Native.LastError());
            return new Clip(ClipHandle.Wrap(clip));
        }

        /// <summary>N, the number of frames, at least 1.</summary>
        public uint FrameCount
        {
            get { return Native.headeye_clip_frame_count(Handle()); }
        }

        /// <summary>
        /// Frames first .. first + frames.Length - 1 into frames. Throws
        /// HeadeyeException when they run past FrameCount.
        /// </summary>
        public void Evaluate(uint first, Frame[] frames)
        {
            if (frames == null) throw new ArgumentNullException("frames");
            if (Native.headeye_clip_evaluate(Handle(), first, (uint)frames.Length, frames) != 0)
            {
                throw new HeadeyeException(Native.LastError());
            }
        }

        /// <summary>Frames first .. first + count - 1 as a new array.</summary>
        public Frame[] Evaluate(uint first, uint count)
        {
            if (count > FrameCount)
            {
                // Checked here too so that a huge count fails before the
                // array is allocated.
                throw new HeadeyeException("count: " + count + " is more than the clip's " +
                                           FrameCount + " frames");
            }
            var frames = new Frame[count];
            Evaluate(first, frames);
            return frames;
        }

        public void Dispose() { handle_.Dispose(); }

        private ClipHandle Handle()
        {
            if (handle_.IsClosed) throw new ObjectDisposedException("Headeye.Clip");
            return handle_;
        }
    }
}
