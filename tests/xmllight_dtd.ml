(* xml-light 2.4's DTD reader alone, on each DTD file named, as Xml.parse_file reads the DTD
   a DOCTYPE names (Dtd.parse_file, then Dtd.check). Prints one line per file:
   "OK<TAB>items", "REJECT<TAB>check<TAB>message<TAB>items",
   "REJECT<TAB>parse<TAB>message" (Dtd.parse_error), "REJECT<TAB>xml<TAB>message" (an Xml.error
   raised by the lexer inside the DTD), "REJECT<TAB>notfound<TAB>name" or
   "REJECT<TAB>other<TAB>exception". The items are written as airlint's reader writes them. *)
open Dtd

let rec child = function
  | DTDTag s -> "tag:" ^ s
  | DTDPCData -> "pcdata"
  | DTDOptional c -> "opt(" ^ child c ^ ")"
  | DTDZeroOrMore c -> "star(" ^ child c ^ ")"
  | DTDOneOrMore c -> "plus(" ^ child c ^ ")"
  | DTDChoice l -> "choice(" ^ String.concat "," (List.map child l) ^ ")"
  | DTDChildren l -> "seq(" ^ String.concat "," (List.map child l) ^ ")"

let kind = function
  | DTDCData -> "cdata"
  | DTDNMToken -> "nmtoken"
  | DTDEnum l -> "enum(" ^ String.concat "|" l ^ ")"
  | DTDID -> "id"
  | DTDIDRef -> "idref"

let default = function
  | DTDDefault v -> "default:" ^ String.escaped v
  | DTDRequired -> "required"
  | DTDImplied -> "implied"
  | DTDFixed v -> "fixed:" ^ String.escaped v

let item = function
  | DTDElement (name, DTDEmpty) -> "element " ^ name ^ " empty"
  | DTDElement (name, DTDAny) -> "element " ^ name ^ " any"
  | DTDElement (name, DTDChild c) -> "element " ^ name ^ " " ^ child c
  | DTDAttribute (tag, name, t, d) -> "attribute " ^ tag ^ " " ^ name ^ " " ^ kind t ^ " " ^ default d

let () =
  Dtd._raises (fun f -> Xml.File_not_found f);
  for i = 1 to Array.length Sys.argv - 1 do
    let f = Sys.argv.(i) in
    match (try Ok (Dtd.parse_file f) with e -> Error e) with
    | Ok items ->
      let shown = String.concat ";" (List.map item items) in
      (match Dtd.check items with
       | _ -> Printf.printf "OK\t%s\n" shown
       | exception Check_error e -> Printf.printf "REJECT\tcheck\t%s\t%s\n" (check_error e) shown)
    | Error (Parse_error e) -> Printf.printf "REJECT\tparse\t%s\n" (parse_error e)
    | Error (Xml.File_not_found name) -> Printf.printf "REJECT\tnotfound\t%s\n" name
    | Error e -> Printf.printf "REJECT\tother\t%s\n" (Printexc.to_string e)
  done
