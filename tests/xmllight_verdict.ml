(* Paparazzi's parser, xml-light 2.4, on each file named: "OK", or
   "REJECT<TAB>message<TAB>line<TAB>first-last<TAB>abs-first-abs-last<TAB>full text" for an
   Xml.Error (Xml.error_msg, Xml.line, Xml.range, Xml.abs_range, Xml.error), or
   "REJECT<TAB>dtd<TAB>full text" for a Dtd.Parse_error (an internal subset xml-light cannot
   read), "REJECT<TAB>other<TAB>exception" for anything else. DTDs are not loaded (prove off), as
   airlint judges the file alone. *)
let () =
  let p = XmlParser.make () in
  XmlParser.prove p false;
  XmlParser.resolve p (fun _ -> Dtd.check []);
  for i = 1 to Array.length Sys.argv - 1 do
    let f = Sys.argv.(i) in
    try ignore (XmlParser.parse p (XmlParser.SFile f)); Printf.printf "OK\n"
    with
    | Xml.Error ((msg, pos) as e) ->
      let first, last = Xml.range pos and abs_first, abs_last = Xml.abs_range pos in
      Printf.printf "REJECT\t%s\t%d\t%d-%d\t%d-%d\t%s\n" (Xml.error_msg msg) (Xml.line pos)
        first last abs_first abs_last (Xml.error e)
    | Dtd.Parse_error e -> Printf.printf "REJECT\tdtd\t%s\n" (Dtd.parse_error e)
    | e -> Printf.printf "REJECT\tother\t%s\n" (Printexc.to_string e)
  done
